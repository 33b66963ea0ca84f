#pragma once
// CudaSolver<P, D>: the CUDA backend for one precision policy and dimension. Included by one .cu
// file per policy (cuda_solver_<policy>.cu), which instantiates make_cuda_solver_for<P>.
//
// It does what CpuSolver does, step for step, with one thread per particle in place of each
// OpenMP loop and the same shared per-particle physics (core/interaction.hpp, core/integrate.hpp):
//   begin_step: bin (cell_of, inside, linear; out-of-domain flag) -> stable sort by cell
//               (cub radix sort of (lin, index), the unique stable order, as the CPU's counting
//               sort) -> cell start table -> gather x, cell, v, a, lin, id -> density + EOS ->
//               kick (dt_prev > 0) -> forces, dtc and non-finite flag -> dt = courant * min dtc
//   end_step:   kick_drift
// Particle arrays stay on the device in the SoA layout of HostParticles; the host copy (hp_) is
// only the staging area for the initial upload, snapshots and checkpoints, which therefore go
// through the same HostParticles code as the CPU backend.
#include <cuda_runtime.h>

#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_reduce.cuh>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <istream>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "core/integrate.hpp"
#include "core/interaction.hpp"
#include "core/precision.hpp"
#include "cuda/cuda_factories.hpp"
#include "cuda/device_buffer.cuh"
#include "sim/host_particles.hpp"
#include "sim/solver.hpp"

namespace gridsph::cuda_detail {
namespace {

constexpr int kBlockPair = 128;  // density and force kernels (register-heavy gathers)
constexpr int kBlock = 256;      // everything else

inline int blocks_for(int64_t n, int bs) { return int((n + bs - 1) / bs); }

__device__ __forceinline__ bool finite_d(double x) { return ::isfinite(x); }

// ---- kernels ----------------------------------------------------------------------------------

// Linear cell of every particle; a particle outside the domain gets 0 and raises *outside to the
// largest such index (the CPU's reduction(max)).
template <class P, int D>
__global__ void bin_kernel(FluidView<P, D> f, GridFrame<D> g, int* outside) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n) return;
  const auto c = P::cell_of(P::template load<D>(f.x, f.cell, i), g);
  if (g.inside(c)) {
    f.lin[i] = g.linear(c);
  } else {
    f.lin[i] = 0;
    atomicMax(outside, i);
  }
}

__global__ void iota_kernel(int32_t* out, int n) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) out[i] = i;
}

// start[c] = first sorted particle with lin >= c (lower bound), for c = 0 .. ncells; so
// start[c] .. start[c+1] is cell c's range and start[ncells] = n.
__global__ void cell_start_kernel(const int32_t* __restrict__ sorted_lin, int n, int ncells,
                                  int32_t* __restrict__ start) {
  const int c = blockIdx.x * blockDim.x + threadIdx.x;
  if (c > ncells) return;
  int lo = 0, hi = n;
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (sorted_lin[mid] < c) lo = mid + 1;
    else hi = mid;
  }
  start[c] = lo;
}

// dst[k] = src[perm[k]] for the arrays the CPU permutes (x, cell, v, a, id; lin comes sorted from
// the radix sort). rho, p and dtc are recomputed every step and are not carried, as on the CPU.
template <class P, int D>
__global__ void gather_kernel(FluidView<P, D> src, FluidView<P, D> dst, const int32_t* __restrict__ perm) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= src.n) return;
  const int j = perm[k];
  for (int d = 0; d < D; ++d) {
    dst.x[d][k] = src.x[d][j];
    if constexpr (P::cell_relative) dst.cell[d][k] = src.cell[d][j];
    dst.v[d][k] = src.v[d][j];
    dst.a[d][k] = src.a[d][j];
  }
  dst.id[k] = src.id[j];
}

template <class P, int D>
__global__ void __launch_bounds__(kBlockPair)
    density_kernel(FluidView<P, D> f, CellTable fc, BoundaryView<P, D> b, CellTable bc, GridFrame<D> g,
                   Constants<typename P::Real, D> k) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n) return;
  const auto rho = density_of<P, D>(i, f, fc, b, bc, g, k);
  f.rho[i] = rho;
  f.p[i] = k.eos.pressure(rho);
}

template <class P, int D>
__global__ void kick_kernel(FluidView<P, D> f, double half_dt) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < f.n) kick<P, D>(i, f, half_dt);
}

template <class P, int D>
__global__ void __launch_bounds__(kBlockPair)
    force_kernel(FluidView<P, D> f, CellTable fc, BoundaryView<P, D> b, CellTable bc, GridFrame<D> g,
                 Constants<typename P::Real, D> k, int* bad) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n) return;
  const auto r = force_of<P, D>(i, f, fc, b, bc, g, k);
  bool ok = finite_d(double(r.dt)) && finite_d(double(f.rho[i]));
  for (int d = 0; d < D; ++d) {
    f.a[d][i] = r.a[d];
    ok = ok && finite_d(double(r.a[d]));
  }
  f.dtc[i] = r.dt;
  if (!ok) atomicAdd(bad, 1);
}

template <class P, int D>
__global__ void kick_drift_kernel(FluidView<P, D> f, double dt, GridFrame<D> g) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < f.n) kick_drift<P, D>(i, f, dt, g);
}

// ---- device storage ---------------------------------------------------------------------------

// Device mirror of HostParticles' fluid arrays. `full` = false leaves out rho, p, dtc (the reorder
// scratch needs only the permuted arrays).
template <class P, int D>
struct DeviceFluid {
  using Real = typename P::Real;
  using Vel = typename P::Vel;
  using Coord = typename P::Coord;
  DeviceBuffer<Coord> x[D];
  DeviceBuffer<int32_t> cell[D];
  DeviceBuffer<Vel> v[D];
  DeviceBuffer<Real> a[D];
  DeviceBuffer<Real> rho, p, dtc;
  DeviceBuffer<int32_t> lin;
  DeviceBuffer<uint32_t> id;
  int n = 0;

  void allocate(size_t count, bool full) {
    n = int(count);
    for (int d = 0; d < D; ++d) {
      x[d].resize(count);
      if (P::cell_relative) cell[d].resize(count);
      v[d].resize(count);
      a[d].resize(count);
    }
    if (full) {
      rho.resize(count);
      p.resize(count);
      dtc.resize(count);
    }
    lin.resize(count);
    id.resize(count);
  }
  FluidView<P, D> view() const {
    FluidView<P, D> f;
    f.n = n;
    for (int d = 0; d < D; ++d) {
      f.x[d] = x[d].data();
      f.cell[d] = P::cell_relative ? cell[d].data() : nullptr;
      f.v[d] = v[d].data();
      f.a[d] = a[d].data();
    }
    f.rho = rho.data();
    f.p = p.data();
    f.dtc = dtc.data();
    f.lin = lin.data();
    f.id = id.data();
    return f;
  }
  // Swap the arrays the reorder writes (everything but rho, p, dtc) with `o`.
  void swap_permuted(DeviceFluid& o) {
    for (int d = 0; d < D; ++d) {
      x[d].swap(o.x[d]);
      cell[d].swap(o.cell[d]);
      v[d].swap(o.v[d]);
      a[d].swap(o.a[d]);
    }
    lin.swap(o.lin);
    id.swap(o.id);
  }
};

template <class P, int D>
struct DeviceBoundary {
  using Coord = typename P::Coord;
  DeviceBuffer<Coord> x[D];
  DeviceBuffer<int32_t> cell[D];
  int n = 0;
  BoundaryView<P, D> view() const {
    BoundaryView<P, D> b;
    b.n = n;
    for (int d = 0; d < D; ++d) {
      b.x[d] = x[d].data();
      b.cell[d] = P::cell_relative ? cell[d].data() : nullptr;
    }
    return b;
  }
};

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
template <class T>
T fetch_one(const T* p, cudaStream_t s) {
  T v{};
  GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(&v, p, sizeof(T), cudaMemcpyDeviceToHost, s));
  GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(s));
  return v;
}

// Page-locked host memory for the few values read back every step.
struct PinnedFlags {
  int outside = -1;
  int bad = 0;
  double dt_min = 0;  // holds a Real (float or double), copied through raw bytes
};

// The stream, the timing events and the pinned flags of one solver, released in the right order
// even when the constructor throws half-way.
struct RuntimeHandles {
  cudaStream_t stream = nullptr;
  cudaEvent_t ev[7] = {};
  PinnedFlags* pinned = nullptr;

  RuntimeHandles() = default;
  RuntimeHandles(const RuntimeHandles&) = delete;
  RuntimeHandles& operator=(const RuntimeHandles&) = delete;
  void create() {
    GRIDSPH_CUDA_CHECK(cudaStreamCreateWithFlags(&stream, cudaStreamNonBlocking));
    for (auto& e : ev) GRIDSPH_CUDA_CHECK(cudaEventCreate(&e));
    GRIDSPH_CUDA_CHECK(cudaMallocHost(reinterpret_cast<void**>(&pinned), sizeof(PinnedFlags)));
    *pinned = PinnedFlags{};
  }
  ~RuntimeHandles() {
    if (stream) cudaStreamSynchronize(stream);
    for (auto& e : ev)
      if (e) cudaEventDestroy(e);
    if (pinned) cudaFreeHost(pinned);
    if (stream) cudaStreamDestroy(stream);
  }
};

// ---- the solver -------------------------------------------------------------------------------

template <class P, int D>
class CudaSolver final : public Solver {
  using Real = typename P::Real;
  using Vel = typename P::Vel;
  using Coord = typename P::Coord;

 public:
  explicit CudaSolver(const SolverSetup& s)
      : g_(make_frame<D>(s)), k_(Constants<Real, D>::make(s.physics)), rho0_(s.physics.rho0) {
    hp_.init(s, g_);
    ncells_ = int(g_.cell_count());
    sort_bits_ = 1;
    while (sort_bits_ < 31 && (int64_t(1) << sort_bits_) < int64_t(ncells_)) ++sort_bits_;
    hp_.sort_boundary(g_, bstart_host_);  // boundary particles never move: sorted once, as on the CPU

    rt_.create();
    stream_ = rt_.stream;
    ev_ = rt_.ev;
    pinned_ = rt_.pinned;

    // Everything the steps use is allocated here: no allocation per step.
    const size_t n = hp_.nf(), m = hp_.nb();
    f_.allocate(n, true);
    scratch_.allocate(n, false);
    perm_.resize(n);
    iota_.resize(n);
    fstart_.resize(size_t(ncells_) + 1);
    bstart_.resize(size_t(ncells_) + 1);
    flags_.resize(2);  // [0] outside, [1] bad
    dt_min_.resize(1);
    b_.n = int(m);
    for (int d = 0; d < D; ++d) {
      b_.x[d].resize(m);
      if (P::cell_relative) b_.cell[d].resize(m);
    }
    size_t sort_bytes = 0, min_bytes = 0;
    GRIDSPH_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, sort_bytes, as_keys(f_.lin), as_keys(scratch_.lin),
                                                       iota_.data(), perm_.data(), int(n), 0, sort_bits_,
                                                       stream_));
    GRIDSPH_CUDA_CHECK(cub::DeviceReduce::Min(nullptr, min_bytes, f_.dtc.data(), dt_min_.data(), int(n), stream_));
    temp_.resize(std::max<size_t>(std::max(sort_bytes, min_bytes), 1));

    upload_fluid();
    upload_boundary();
    upload(bstart_, bstart_host_, stream_);
    if (n > 0) {
      iota_kernel<<<blocks_for(int64_t(n), kBlock), kBlock, 0, stream_>>>(iota_.data(), int(n));
      GRIDSPH_CUDA_LAUNCH_CHECK();
    }
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream_));
  }

  ~CudaSolver() override {
    if (stream_) cudaStreamSynchronize(stream_);  // before the buffers are freed
  }
  CudaSolver(const CudaSolver&) = delete;
  CudaSolver& operator=(const CudaSolver&) = delete;

  std::string backend() const override { return "cuda"; }
  std::string precision() const override { return P::name; }
  int dim() const override { return D; }
  size_t n_fluid() const override { return hp_.nf(); }
  size_t n_boundary() const override { return hp_.nb(); }

  double begin_step(double dt_prev) override {
    const int n = f_.n;
    GRIDSPH_CUDA_CHECK(cudaEventRecord(ev_[0], stream_));
    sort_fluid();
    GRIDSPH_CUDA_CHECK(cudaEventRecord(ev_[1], stream_));

    const auto f = f_.view();
    const auto b = b_.view();
    const CellTable fc{fstart_.data()}, bc{bstart_.data()};
    if (n > 0) {
      density_kernel<P, D><<<blocks_for(n, kBlockPair), kBlockPair, 0, stream_>>>(f, fc, b, bc, g_, k_);
      GRIDSPH_CUDA_LAUNCH_CHECK();
    }
    GRIDSPH_CUDA_CHECK(cudaEventRecord(ev_[2], stream_));

    if (dt_prev > 0 && n > 0) {
      kick_kernel<P, D><<<blocks_for(n, kBlock), kBlock, 0, stream_>>>(f, 0.5 * dt_prev);
      GRIDSPH_CUDA_LAUNCH_CHECK();
    }
    GRIDSPH_CUDA_CHECK(cudaEventRecord(ev_[3], stream_));

    GRIDSPH_CUDA_CHECK(cudaMemsetAsync(flags_.data() + 1, 0, sizeof(int), stream_));
    if (n > 0) {
      force_kernel<P, D><<<blocks_for(n, kBlockPair), kBlockPair, 0, stream_>>>(f, fc, b, bc, g_, k_,
                                                                               flags_.data() + 1);
      GRIDSPH_CUDA_LAUNCH_CHECK();
      size_t bytes = temp_.size();
      GRIDSPH_CUDA_CHECK(cub::DeviceReduce::Min(temp_.data(), bytes, f_.dtc.data(), dt_min_.data(), n, stream_));
      GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(&pinned_->dt_min, dt_min_.data(), sizeof(Real), cudaMemcpyDeviceToHost,
                                         stream_));
    }
    GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(&pinned_->bad, flags_.data() + 1, sizeof(int), cudaMemcpyDeviceToHost,
                                       stream_));
    GRIDSPH_CUDA_CHECK(cudaEventRecord(ev_[4], stream_));
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream_));

    times_.search += elapsed(ev_[0], ev_[1]);
    times_.density += elapsed(ev_[1], ev_[2]);
    times_.integrate += elapsed(ev_[2], ev_[3]);
    times_.forces += elapsed(ev_[3], ev_[4]);
    collect_end_step_time();

    if (pinned_->bad) report_non_finite();
    double dt_min = 1e300;
    if (n > 0) {
      Real r;
      std::memcpy(&r, &pinned_->dt_min, sizeof(Real));
      dt_min = double(r);
    }
    return double(k_.courant) * dt_min;
  }

  void end_step(double dt) override {
    collect_end_step_time();  // a second end_step without begin_step: keep the first one's time
    GRIDSPH_CUDA_CHECK(cudaEventRecord(ev_[5], stream_));
    if (f_.n > 0) {
      kick_drift_kernel<P, D><<<blocks_for(f_.n, kBlock), kBlock, 0, stream_>>>(f_.view(), dt, g_);
      GRIDSPH_CUDA_LAUNCH_CHECK();
    }
    GRIDSPH_CUDA_CHECK(cudaEventRecord(ev_[6], stream_));
    end_step_pending_ = true;  // read at the next synchronisation; end_step itself does not wait
  }

  void snapshot(Snapshot& out) const override {
    download_fluid(false);
    hp_.fill_snapshot(out, g_, rho0_);
  }

  void save_state(std::ostream& o) const override {
    download_fluid(true);
    hp_.save(o);
  }
  void load_state(std::istream& in) override {
    hp_.load(in);
    check_loaded_sizes();
    upload_fluid();
    upload_boundary();
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream_));
  }

  PhaseTimes times() const override {
    collect_end_step_time();
    return times_;
  }
  void reset_times() override {
    collect_end_step_time();
    times_ = PhaseTimes{};
  }
  double bytes_per_particle() const override {
    // Device storage as HostParticles counts it, plus the reorder scratch (a second copy of the
    // permuted fluid arrays), the permutation and the sort's index input, and CUB's temporary.
    const double nf = double(hp_.nf()), all = double(hp_.nf() + hp_.nb());
    const double scratch = D * (sizeof(Coord) + (P::cell_relative ? 4 : 0) + sizeof(Vel) + sizeof(Real)) + 4 + 4;
    return hp_.bytes_per_particle(size_t(ncells_)) + (scratch + 8.0) * nf / all + double(temp_.bytes()) / all;
  }

 private:
  // The cell keys are >= 0: sorted as unsigned, bits [0, sort_bits_) only.
  static uint32_t* as_keys(const DeviceBuffer<int32_t>& b) { return reinterpret_cast<uint32_t*>(b.data()); }
  static double elapsed(cudaEvent_t a, cudaEvent_t b) {
    float ms = 0;
    GRIDSPH_CUDA_CHECK(cudaEventElapsedTime(&ms, a, b));
    return 1e-3 * double(ms);
  }
  void collect_end_step_time() const {
    if (!end_step_pending_) return;
    GRIDSPH_CUDA_CHECK(cudaEventSynchronize(ev_[6]));
    times_.integrate += elapsed(ev_[5], ev_[6]);
    end_step_pending_ = false;
  }

  // Boundary particles never move: bin and sort them once, on the host, exactly as the CPU
  // backend does (a stable counting sort gives the same unique order as its CellSorter).
  void sort_fluid() {
    const int n = f_.n;
    const auto f = f_.view();
    GRIDSPH_CUDA_CHECK(cudaMemsetAsync(flags_.data(), 0xff, sizeof(int), stream_));  // outside = -1
    if (n > 0) {
      bin_kernel<P, D><<<blocks_for(n, kBlock), kBlock, 0, stream_>>>(f, g_, flags_.data());
      GRIDSPH_CUDA_LAUNCH_CHECK();
    }
    GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(&pinned_->outside, flags_.data(), sizeof(int), cudaMemcpyDeviceToHost,
                                       stream_));
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream_));
    if (pinned_->outside >= 0) report_outside(pinned_->outside);

    if (n > 0) {
      size_t bytes = temp_.size();
      GRIDSPH_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(temp_.data(), bytes, as_keys(f_.lin), as_keys(scratch_.lin),
                                                         iota_.data(), perm_.data(), n, 0, sort_bits_, stream_));
    }
    cell_start_kernel<<<blocks_for(int64_t(ncells_) + 1, kBlock), kBlock, 0, stream_>>>(scratch_.lin.data(), n,
                                                                                         ncells_, fstart_.data());
    GRIDSPH_CUDA_LAUNCH_CHECK();
    if (n > 0) {
      gather_kernel<P, D><<<blocks_for(n, kBlock), kBlock, 0, stream_>>>(f, scratch_.view(), perm_.data());
      GRIDSPH_CUDA_LAUNCH_CHECK();
    }
    f_.swap_permuted(scratch_);
  }

  [[noreturn]] void report_outside(int i) {
    Coord x[D];
    int32_t c[D] = {};
    for (int d = 0; d < D; ++d) {
      x[d] = fetch_one(f_.x[d].data() + i, stream_);
      if (P::cell_relative) c[d] = fetch_one(f_.cell[d].data() + i, stream_);
    }
    Coord* xs[D];
    int32_t* cs[D];
    for (int d = 0; d < D; ++d) {
      xs[d] = &x[d];
      cs[d] = &c[d];
    }
    const auto pos = P::template load<D>(xs, cs, 0);
    const uint32_t pid = fetch_one(f_.id.data() + i, stream_);
    throw SolverError(fmt::format("fluid particle {} left the domain at ({})", pid,
                                  format_position<D>(P::to_double(pos, g_))));
  }

  [[noreturn]] void report_non_finite() {
    download_fluid(true);
    for (size_t i = 0; i < hp_.nf(); ++i) {
      bool ok = std::isfinite(double(hp_.rho[i])) && std::isfinite(double(hp_.dtc[i]));
      for (int d = 0; d < D; ++d) ok = ok && std::isfinite(double(hp_.a[d][i]));
      if (!ok)
        throw SolverError(fmt::format("fluid particle {} has a non-finite density or acceleration "
                                      "(density {})", hp_.id[i], double(hp_.rho[i])));
    }
    throw SolverError("non-finite value in the force evaluation");
  }

  // Device -> hp_. `all` adds the arrays only a checkpoint needs (a, dtc, lin).
  void download_fluid(bool all) const {
    collect_end_step_time();
    for (int d = 0; d < D; ++d) {
      download(hp_.x[d], f_.x[d], stream_);
      if (P::cell_relative) download(hp_.cell[d], f_.cell[d], stream_);
      download(hp_.v[d], f_.v[d], stream_);
      if (all) download(hp_.a[d], f_.a[d], stream_);
    }
    download(hp_.rho, f_.rho, stream_);
    download(hp_.p, f_.p, stream_);
    if (all) {
      download(hp_.dtc, f_.dtc, stream_);
      download(hp_.lin, f_.lin, stream_);
    }
    download(hp_.id, f_.id, stream_);
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream_));
  }
  void upload_fluid() {
    for (int d = 0; d < D; ++d) {
      upload(f_.x[d], hp_.x[d], stream_);
      if (P::cell_relative) upload(f_.cell[d], hp_.cell[d], stream_);
      upload(f_.v[d], hp_.v[d], stream_);
      upload(f_.a[d], hp_.a[d], stream_);
    }
    upload(f_.rho, hp_.rho, stream_);
    upload(f_.p, hp_.p, stream_);
    upload(f_.dtc, hp_.dtc, stream_);
    upload(f_.lin, hp_.lin, stream_);
    upload(f_.id, hp_.id, stream_);
  }
  void upload_boundary() {
    for (int d = 0; d < D; ++d) {
      upload(b_.x[d], hp_.bx[d], stream_);
      if (P::cell_relative) upload(b_.cell[d], hp_.bcell[d], stream_);
    }
  }
  void check_loaded_sizes() const {
    const size_t n = hp_.nf(), m = hp_.nb(), cn = P::cell_relative ? n : 0, cm = P::cell_relative ? m : 0;
    bool ok = hp_.rho.size() == n && hp_.p.size() == n && hp_.dtc.size() == n && hp_.lin.size() == n &&
              hp_.blin.size() == m;
    for (int d = 0; d < D; ++d)
      ok = ok && hp_.x[d].size() == n && hp_.cell[d].size() == cn && hp_.v[d].size() == n &&
           hp_.a[d].size() == n && hp_.bx[d].size() == m && hp_.bcell[d].size() == cm;
    if (!ok) throw std::runtime_error("checkpoint: array sizes do not match this precision mode and case");
  }

  GridFrame<D> g_;
  Constants<Real, D> k_;
  double rho0_;
  int ncells_ = 1;
  int sort_bits_ = 1;
  mutable HostParticles<P, D> hp_;  // staging copy: initial upload, snapshots, checkpoints
  std::vector<int32_t> bstart_host_;

  // Declared before the device buffers, so destroyed after them; its destructor waits for the
  // stream first.
  RuntimeHandles rt_;
  cudaStream_t stream_ = nullptr;
  cudaEvent_t* ev_ = nullptr;  // rt_.ev: [0..4] begin_step phases, [5..6] end_step
  PinnedFlags* pinned_ = nullptr;

  DeviceFluid<P, D> f_, scratch_;
  DeviceBoundary<P, D> b_;
  DeviceBuffer<int32_t> perm_, iota_, fstart_, bstart_, flags_;
  DeviceBuffer<Real> dt_min_;
  DeviceBuffer<unsigned char> temp_;  // CUB temporary storage (sort and reduction)

  mutable PhaseTimes times_;
  mutable bool end_step_pending_ = false;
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
