#pragma once
// CudaSolver<P, D>: the CUDA backend for one precision policy and dimension, a SolverBase that
// supplies the device parts of a step. Included by the per-policy translation units that CMake
// generates (cuda_solver_policy.cu.in), each of which instantiates make_cuda_solver_for<P>.
//
// It does what CpuSolver does, step for step, with one thread per particle in place of each
// OpenMP loop and the same shared per-particle physics:
//   sort:      bin (cell, or the last bin for a particle to remove) -> cub radix sort of the keys
//              (bin, id), the CPU's order -> record the removed -> gather of every permuted field
//              of the list -> cell start table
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

// The first src.size() values of a device array (its capacity may be larger: removed particles
// leave room at the end).
template <class T>
void upload(DeviceBuffer<T>& dst, const std::vector<T>& src, cudaStream_t s) {
  if (dst.size() < src.size())
    throw std::runtime_error(fmt::format("cuda backend: {} values for a device array of {}", src.size(), dst.size()));
  if (!src.empty())
    GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(dst.data(), src.data(), src.size() * sizeof(T), cudaMemcpyHostToDevice, s));
}
template <class T>
void download(std::vector<T>& dst, const DeviceBuffer<T>& src, size_t count, cudaStream_t s) {
  dst.resize(count);
  if (count > 0) GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(dst.data(), src.data(), count * sizeof(T), cudaMemcpyDeviceToHost, s));
}

// Page-locked host memory for the few values read back every step.
struct PinnedFlags {
  int lost = 0;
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
    // Sort keys (bin, id): the bins 0 .. ncells (ncells: removed) above the ids' bits.
    auto bits_for = [](uint64_t max_value) {
      int b = 1;
      while (b < 63 && (uint64_t(1) << b) <= max_value) ++b;
      return b;
    };
    id_bits_ = bits_for(hp_.n_fluid_initial > 0 ? hp_.n_fluid_initial - 1 : 0);
    key_bits_ = id_bits_ + bits_for(uint64_t(ncells_));

    // Everything the steps use is allocated here, at the initial particle count: no allocation
    // per step (removed particles shorten n_, not the arrays).
    const size_t n = hp_.nf(), m = hp_.nb();
    resize_fields(f_, n);
    resize_fields(scratch_, n, kPermuted);
    resize_fields(b_, m);
    perm_.resize(n);
    iota_.resize(n);
    keys_.resize(n);
    keys_sorted_.resize(n);
    fstart_.resize(size_t(ncells_) + 1);
    bstart_dev_.resize(size_t(ncells_) + 1);
    flags_.resize(2);  // [0] outside, [1] bad
    dt_min_.resize(1);
    size_t sort_bytes = 0, min_bytes = 0;
    GRIDSPH_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, sort_bytes, keys_.data(), keys_sorted_.data(),
                                                       iota_.data(), perm_.data(), int(n), 0, key_bits_, stream));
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
  FluidView<P, D> fluid() const {
    auto f = f_.view();
    f.n = n_;
    return f;
  }

  // Bin (the removed particles into the last bin), sort by (bin, id), record and drop the removed
  // ones, gather the kept ones into the new order, and the cell table.
  void sort() override {
    const int n = n_;
    GRIDSPH_CUDA_CHECK(cudaMemsetAsync(flags_.data(), 0, sizeof(int), stream));  // lost = 0
    if (n > 0)
      launch("bin", bin_kernel<P, D>, blocks_for(n, kBlock), kBlock, stream, fluid(), g_, this->rho_min_,
             this->rho_max_, int32_t(ncells_), id_bits_, keys_.data(), flags_.data());
    GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(&pinned->lost, flags_.data(), sizeof(int), cudaMemcpyDeviceToHost, stream));
    if (n > 0) {
      size_t bytes = temp_.size();
      GRIDSPH_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(temp_.data(), bytes, keys_.data(), keys_sorted_.data(),
                                                         iota_.data(), perm_.data(), n, 0, key_bits_, stream));
    }
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
    const int lost = pinned->lost, keep = n - lost;
    if (lost > 0) {  // rare: record them from the host copy, in the order before the reorder
      pull(kSnapshot);
      std::vector<int32_t> tail;
      download(tail, perm_, size_t(n), stream);
      GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
      this->record_lost(tail.data() + keep, size_t(lost));
      resize_fields(hp_.f, size_t(keep));  // the host copy's count follows (its values are stale)
    }
    auto dst = scratch_.view();
    dst.n = keep;
    if (keep > 0)
      launch("gather", gather_kernel<P, D>, blocks_for(keep, kBlock), kBlock, stream, fluid(), dst,
             static_cast<const int32_t*>(perm_.data()));
    f_.swap_fields(scratch_, kPermuted);
    n_ = keep;
    launch("cell_start", cell_start_kernel, blocks_for(int64_t(ncells_) + 1, kBlock), kBlock, stream,
           static_cast<const int32_t*>(f_.lin.data()), keep, ncells_, fstart_.data());
  }

  void density(double dt_prev) override {
    const int n = n_;
    if (n == 0) return;
    const auto f = fluid();
    const CellTable fc{fstart_.data()}, bc{bstart_dev_.data()};
    launch("density", density_kernel<P, D>, blocks_for(n, kBlockPair), kBlockPair, stream, f, fc, b_.view(), bc, g_,
           k_);
    if (dt_prev > 0) launch("kick", kick_kernel<P, D>, blocks_for(n, kBlock), kBlock, stream, f, 0.5 * dt_prev);
  }

  ForceSummary forces() override {
    const int n = n_;
    GRIDSPH_CUDA_CHECK(cudaMemsetAsync(flags_.data() + 1, 0, sizeof(int), stream));
    if (n > 0) {
      const CellTable fc{fstart_.data()}, bc{bstart_dev_.data()};
      launch("force", force_kernel<P, D>, blocks_for(n, kBlockPair), kBlockPair, stream, fluid(), fc, b_.view(),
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
    const int n = n_;
    if (n > 0) launch("kick_drift", kick_drift_kernel<P, D>, blocks_for(n, kBlock), kBlock, stream, fluid(), dt, g_);
    // No wait: the next begin_step's first synchronisation covers it.
  }

  void pull(unsigned flags) const override {
    Fluid::visit(
        [this, flags](auto tag, auto& host, const auto& dev) {
          if (tag.flags & flags) download(host, dev, size_t(n_), stream);
        },
        hp_.f, f_);
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
  }
  void push() override {
    n_ = int(hp_.nf());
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

  int id_bits_ = 1, key_bits_ = 2;
  int n_ = 0;  // fluid particles in the run (the arrays' first n_ entries)
  Fluid f_, scratch_;
  Boundary b_;
  DeviceBuffer<int32_t> perm_, iota_, fstart_, bstart_dev_, flags_;
  DeviceBuffer<uint64_t> keys_, keys_sorted_;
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
