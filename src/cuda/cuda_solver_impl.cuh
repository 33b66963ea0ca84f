#pragma once
// CudaSolver<P, D>: the CUDA backend for one precision policy and dimension, a SolverBase that
// supplies the device parts of a step. Included by the per-policy translation units that CMake
// generates (cuda_solver_policy.cu.in), each of which instantiates make_cuda_solver_for<P>.
//
// It does what CpuSolver does, step for step, with one thread per particle in place of each
// OpenMP loop and the same shared per-particle physics:
//   sort:      bin (cell_of, inside, linear; out-of-domain flag) -> stable sort by cell (cub radix
//              sort of (lin, index): the unique stable order, as the CPU's counting sort) -> cell
//              start table -> gather of every permuted field of the list
//   density:   density + EOS -> kick (dt_prev > 0)
//   forces:    forces, dtc and non-finite count -> min dtc
//   integrate: kick_drift
// The particle arrays live on the device (FluidArrays over DeviceBuffer, the list's layout); the
// base's host copy is the staging area for the initial upload, snapshots and checkpoints.
#include <cuda_runtime.h>

#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_reduce.cuh>

#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cuda/cuda_factories.hpp"
#include "cuda/cuda_kernels.cuh"
#include "cuda/device_buffer.cuh"
#include "cuda/event_clock.cuh"
#include "cuda/launch.cuh"
#include "particles/particle_arrays.hpp"
#include "particles/solver_base.hpp"

namespace gridsph::cuda_detail {
namespace {

template <class T>
void upload(DeviceBuffer<T>& dst, const std::vector<T>& src, cudaStream_t s) {
  if (dst.size() != src.size())
    throw std::runtime_error(fmt::format("cuda backend: array of {} values where {} were expected",
                                         src.size(), dst.size()));
  if (!src.empty())
    GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(dst.data(), src.data(), dst.bytes(), cudaMemcpyHostToDevice, s));
}
template <class T>
void download(std::vector<T>& dst, const DeviceBuffer<T>& src, cudaStream_t s) {
  dst.resize(src.size());
  if (!dst.empty())
    GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(dst.data(), src.data(), src.bytes(), cudaMemcpyDeviceToHost, s));
}

// Page-locked host memory for the few values read back every step.
struct PinnedFlags {
  int outside = -1;
  int bad = 0;
  double dt_min = 0;  // holds a Real (float or double), copied through raw bytes
};

// The stream and the pinned flags of one solver. A base class of CudaSolver, listed before
// SolverBase, so that the stream exists when the base builds its phase clock, and is destroyed
// after every device buffer.
struct CudaRuntime {
  cudaStream_t stream = nullptr;
  PinnedFlags* pinned = nullptr;

  CudaRuntime() {
    GRIDSPH_CUDA_CHECK(cudaStreamCreateWithFlags(&stream, cudaStreamNonBlocking));
    GRIDSPH_CUDA_CHECK(cudaMallocHost(reinterpret_cast<void**>(&pinned), sizeof(PinnedFlags)));
    *pinned = PinnedFlags{};
  }
  ~CudaRuntime() {
    if (stream) cudaStreamSynchronize(stream);
    if (pinned) cudaFreeHost(pinned);
    if (stream) cudaStreamDestroy(stream);
  }
  CudaRuntime(const CudaRuntime&) = delete;
  CudaRuntime& operator=(const CudaRuntime&) = delete;
};

template <class P, int D>
class CudaSolver final : private CudaRuntime, public SolverBase<P, D> {
  using Base = SolverBase<P, D>;
  using Real = typename P::Real;
  using Base::g_, Base::k_, Base::hp_, Base::bstart_, Base::ncells_;
  using Fluid = FluidArrays<P, D, DeviceBuffer>;
  using Boundary = BoundaryArrays<P, D, DeviceBuffer>;

 public:
  explicit CudaSolver(const SolverSetup& s)
      : CudaRuntime(), Base(s, std::make_unique<EventPhaseClock>(CudaRuntime::stream)) {
    sort_bits_ = 1;
    while (sort_bits_ < 31 && (int64_t(1) << sort_bits_) < int64_t(ncells_)) ++sort_bits_;

    // Everything the steps use is allocated here: no allocation per step.
    const size_t n = hp_.nf(), m = hp_.nb();
    resize_fields(f_, n);
    resize_fields(scratch_, n, kPermuted);
    resize_fields(b_, m);
    perm_.resize(n);
    iota_.resize(n);
    keys_sorted_.resize(n);
    fstart_.resize(size_t(ncells_) + 1);
    bstart_dev_.resize(size_t(ncells_) + 1);
    flags_.resize(2);  // [0] outside, [1] bad
    dt_min_.resize(1);
    size_t sort_bytes = 0, min_bytes = 0;
    GRIDSPH_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, sort_bytes, keys(f_.lin), keys_sorted_.data(),
                                                       iota_.data(), perm_.data(), int(n), 0, sort_bits_, stream));
    GRIDSPH_CUDA_CHECK(cub::DeviceReduce::Min(nullptr, min_bytes, f_.dtc.data(), dt_min_.data(), int(n), stream));
    temp_.resize(std::max<size_t>(std::max(sort_bytes, min_bytes), 1));

    push();
    upload(bstart_dev_, bstart_, stream);
    if (n > 0) launch("iota", iota_kernel, blocks_for(int64_t(n), kBlock), kBlock, stream, iota_.data(), int(n));
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
  }

  ~CudaSolver() override {
    if (stream) cudaStreamSynchronize(stream);  // before the buffers are freed
  }
  CudaSolver(const CudaSolver&) = delete;
  CudaSolver& operator=(const CudaSolver&) = delete;

  std::string backend() const override { return "cuda"; }

 private:
  // The cell keys are >= 0: sorted as unsigned, bits [0, sort_bits_) only.
  static uint32_t* keys(const DeviceBuffer<int32_t>& b) { return reinterpret_cast<uint32_t*>(b.data()); }

  void sort() override {
    const int n = int(f_.size());
    const auto f = f_.view();
    GRIDSPH_CUDA_CHECK(cudaMemsetAsync(flags_.data(), 0xff, sizeof(int), stream));  // outside = -1
    if (n > 0) launch("bin", bin_kernel<P, D>, blocks_for(n, kBlock), kBlock, stream, f, g_, flags_.data());
    GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(&pinned->outside, flags_.data(), sizeof(int), cudaMemcpyDeviceToHost, stream));
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
    if (pinned->outside >= 0) this->report_outside(pinned->outside);

    if (n > 0) {
      size_t bytes = temp_.size();
      GRIDSPH_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(temp_.data(), bytes, keys(f_.lin), keys_sorted_.data(),
                                                         iota_.data(), perm_.data(), n, 0, sort_bits_, stream));
    }
    launch("cell_start", cell_start_kernel, blocks_for(int64_t(ncells_) + 1, kBlock), kBlock, stream,
           static_cast<const uint32_t*>(keys_sorted_.data()), n, ncells_, fstart_.data());
    if (n > 0)
      launch("gather", gather_kernel<P, D>, blocks_for(n, kBlock), kBlock, stream, f, scratch_.view(),
             static_cast<const int32_t*>(perm_.data()));
    f_.swap_fields(scratch_, kPermuted);
  }

  void density(double dt_prev) override {
    const int n = int(f_.size());
    if (n == 0) return;
    const auto f = f_.view();
    const CellTable fc{fstart_.data()}, bc{bstart_dev_.data()};
    launch("density", density_kernel<P, D>, blocks_for(n, kBlockPair), kBlockPair, stream, f, fc, b_.view(), bc, g_,
           k_);
    if (dt_prev > 0) launch("kick", kick_kernel<P, D>, blocks_for(n, kBlock), kBlock, stream, f, 0.5 * dt_prev);
  }

  ForceSummary forces() override {
    const int n = int(f_.size());
    GRIDSPH_CUDA_CHECK(cudaMemsetAsync(flags_.data() + 1, 0, sizeof(int), stream));
    if (n > 0) {
      const CellTable fc{fstart_.data()}, bc{bstart_dev_.data()};
      launch("force", force_kernel<P, D>, blocks_for(n, kBlockPair), kBlockPair, stream, f_.view(), fc, b_.view(),
             bc, g_, k_, flags_.data() + 1);
      size_t bytes = temp_.size();
      GRIDSPH_CUDA_CHECK(cub::DeviceReduce::Min(temp_.data(), bytes, f_.dtc.data(), dt_min_.data(), n, stream));
      GRIDSPH_CUDA_CHECK(
          cudaMemcpyAsync(&pinned->dt_min, dt_min_.data(), sizeof(Real), cudaMemcpyDeviceToHost, stream));
    }
    GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(&pinned->bad, flags_.data() + 1, sizeof(int), cudaMemcpyDeviceToHost, stream));
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
    ForceSummary r;
    r.non_finite = pinned->bad;
    if (n > 0) {
      Real v;
      std::memcpy(&v, &pinned->dt_min, sizeof(Real));
      r.dt_min = double(v);
    }
    return r;
  }

  void integrate(double dt) override {
    const int n = int(f_.size());
    if (n > 0) launch("kick_drift", kick_drift_kernel<P, D>, blocks_for(n, kBlock), kBlock, stream, f_.view(), dt, g_);
    // No wait: the next begin_step's first synchronisation covers it.
  }

  void pull(unsigned flags) const override {
    Fluid::visit(
        [this, flags](auto tag, auto& host, const auto& dev) {
          if (tag.flags & flags) download(host, dev, stream);
        },
        hp_.f, f_);
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
  }
  void push() override {
    Fluid::visit([this](auto, const auto& host, auto& dev) { upload(dev, host, stream); }, hp_.f, f_);
    Boundary::visit([this](auto, const auto& host, auto& dev) { upload(dev, host, stream); }, hp_.b, b_);
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
  }

  double scratch_bytes() const override {
    // The reorder scratch (a second copy of the permuted fields), the permutation, the sort's
    // index input and sorted keys, and CUB's temporary.
    const double per_fluid = Fluid::bytes_per_particle(kPermuted) + 4 + 4 + 4;
    return per_fluid * double(hp_.nf()) + double(temp_.bytes());
  }

  int sort_bits_ = 1;
  Fluid f_, scratch_;
  Boundary b_;
  DeviceBuffer<int32_t> perm_, iota_, fstart_, bstart_dev_, flags_;
  DeviceBuffer<uint32_t> keys_sorted_;
  DeviceBuffer<Real> dt_min_;
  DeviceBuffer<unsigned char> temp_;  // CUB temporary storage (sort and reduction)
};

}  // namespace

template <class P>
std::unique_ptr<Solver> make_cuda_solver_for(const SolverSetup& s) {
  switch (s.dim) {
    case 1: return std::make_unique<CudaSolver<P, 1>>(s);
    case 2: return std::make_unique<CudaSolver<P, 2>>(s);
    case 3: return std::make_unique<CudaSolver<P, 3>>(s);
  }
  throw std::invalid_argument(fmt::format("dimension {} is not 1, 2 or 3", s.dim));
}

}  // namespace gridsph::cuda_detail
