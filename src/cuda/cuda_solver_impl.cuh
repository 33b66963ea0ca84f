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
// A scheme other than the paper's ([scheme]) runs scheme_kernels.cuh's kernels in the same places,
// and the symplectic integrator's second evaluation inside integrate (as the CPU backend does).
// The particle arrays live on the device (FluidArrays over DeviceBuffer, the list's layout); the
// base's host copy is the staging area for the initial upload, snapshots and checkpoints.
#include <cuda_runtime.h>

#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_reduce.cuh>
#include <cub/device/device_select.cuh>

#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "cuda/cuda_factories.hpp"
#include "cuda/cuda_kernels.cuh"
#include "cuda/device_buffer.cuh"
#include "cuda/device_frames.cuh"
#include "cuda/event_clock.cuh"
#include "cuda/halo_kernels.cuh"
#include "cuda/launch.cuh"
#include "cuda/measure_kernels.cuh"
#include "cuda/scheme_kernels.cuh"
#include "core/physics/kernel_list.hpp"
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
  int selected = 0;
  int bad = 0;
  double dt_min = 0;  // holds a Real (float or double), copied through raw bytes
};

// The stream and the pinned flags of one solver. A base class of CudaSolver, listed before
// SolverBase, so that the stream exists when the base builds its phase clock, and is destroyed
// after every device buffer.
struct CudaRuntime {
  cudaStream_t stream = nullptr;
  PinnedFlags* pinned = nullptr;

  explicit CudaRuntime(int device) {
    if (device >= 0) {  // a rank of a decomposed run: the device of its local rank, among those there are
      int count = 1;
      GRIDSPH_CUDA_CHECK(cudaGetDeviceCount(&count));
      GRIDSPH_CUDA_CHECK(cudaSetDevice(device % std::max(count, 1)));
    }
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
  using Vel = typename P::Vel;
  using Base::g_, Base::k_, Base::hp_, Base::bstart_, Base::ncells_;
  using Fluid = FluidArrays<P, D, DeviceBuffer>;
  using Boundary = BoundaryArrays<P, D, DeviceBuffer>;

 public:
  explicit CudaSolver(const SolverSetup& s)
      : CudaRuntime(s.device),
        Base(s, std::make_unique<EventPhaseClock>(CudaRuntime::stream)),
        paper_(s.physics.paper_scheme()),
        phys_(s.physics),
        st_(SchemeTerms<Real, D>::make(s.physics)) {
    // Sort keys (bin, id): the bins 0 .. ncells (ncells: removed) above the ids' bits.
    id_bits_ = bits_for(hp_.n_fluid_initial > 0 ? hp_.n_fluid_initial - 1 : 0);
    key_bits_ = id_bits_ + bits_for(uint64_t(ncells_));

    // Everything the steps use is allocated here, with room for the initial particles: no
    // allocation per step (removed particles shorten n_, not the arrays; a process of a
    // decomposed run that receives more than it had grows them, rarely).
    flags_.resize(2);  // [0] lost, [1] bad
    dt_min_.resize(1);
    selected_.resize(1);
    reserve(std::max<size_t>(hp_.nf(), 1));
    push();
    if (verlet()) copy_to_old();  // the previous step's values start as the initial ones
    if (leapfrog_continuity() && hp_.nf() > 0)  // no drho/dt before the first step
      GRIDSPH_CUDA_CHECK(cudaMemsetAsync(rho_n_.data(), 0, hp_.nf() * sizeof(Real), stream));
  }

  ~CudaSolver() override {
    if (stream) cudaStreamSynchronize(stream);  // before the buffers are freed
  }
  CudaSolver(const CudaSolver&) = delete;
  CudaSolver& operator=(const CudaSolver&) = delete;

  std::string backend() const override { return "cuda"; }

  // The query's points, gates and wall parts go to the device, only their sums come back.
  void measure(const MeasureQuery& q, MeasureSums& out) override {
    const int n_points = int(q.n_points()), n_gates = int(q.gates.size());
    out.points.assign(size_t(n_points) * kPointSums, 0.0);
    out.gates.assign(size_t(n_gates) * kGateSums, 0);
    if (n_points > 0) {
      if (m_points_.size() < q.points.size()) m_points_.resize(q.points.size());
      if (m_point_sums_.size() < out.points.size()) m_point_sums_.resize(out.points.size());
      upload(m_points_, q.points, stream);
      with_kernel<D, Real>(phys_.kernel, phys_.h, [&](auto kern) {
        launch("point_sums", point_sums_kernel<P, D, decltype(kern)>, blocks_for(n_points, kBlock), kBlock, stream,
               fluid(), static_cast<const int32_t*>(fstart_.data()), g_, this->own_, kern, phys_.mass,
               static_cast<const double*>(m_points_.data()), n_points, m_point_sums_.data());
      });
      GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(out.points.data(), m_point_sums_.data(), out.points.size() * sizeof(double),
                                         cudaMemcpyDeviceToHost, stream));
    }
    if (n_gates > 0) {
      if (m_gate_sums_.size() < out.gates.size()) m_gate_sums_.resize(out.gates.size());
      GRIDSPH_CUDA_CHECK(cudaMemsetAsync(m_gate_sums_.data(), 0, out.gates.size() * sizeof(unsigned long long), stream));
      for (int k = 0; k < n_gates && n_ > 0; ++k) {
        Vec<D, int32_t> lo, hi;
        if (!gate_cells<D>(q.gates[size_t(k)], g_, lo, hi)) continue;
        launch("gate_sums", gate_sums_kernel<P, D>, int(rows_in_cells<D>(lo, hi)), kMeasureRowBlock, stream, fluid(),
               static_cast<const int32_t*>(fstart_.data()), g_, q.gates[size_t(k)], k, lo, hi, phys_.mass,
               m_gate_sums_.data());
      }
      GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(out.gates.data(), m_gate_sums_.data(),
                                         out.gates.size() * sizeof(unsigned long long), cudaMemcpyDeviceToHost, stream));
    }
    const int n_parts = int(q.parts.size());
    out.parts.assign(size_t(n_parts) * kPartSums, 0);
    if (n_parts > 0) {
      if (m_part_sums_.size() < out.parts.size()) m_part_sums_.resize(out.parts.size());
      GRIDSPH_CUDA_CHECK(cudaMemsetAsync(m_part_sums_.data(), 0, out.parts.size() * sizeof(unsigned long long), stream));
      if (n_ > 0 && b_.view().n > 0)
        with_kernel<D, Real>(phys_.kernel, phys_.h, [&](auto kern) {
          for (int k = 0; k < n_parts; ++k) {
            Vec<D, int32_t> lo, hi;
            if (!part_cells<D>(q.parts[size_t(k)], g_, lo, hi)) continue;
            launch("part_sums", part_sums_kernel<P, D, decltype(kern)>, int(rows_in_cells<D>(lo, hi)),
                   kMeasureRowBlock, stream, fluid(), static_cast<const int32_t*>(fstart_.data()), b_.view(),
                   static_cast<const int32_t*>(bstart_dev_.data()), g_, kern, k_, st_, paper_ ? 1 : 0,
                   q.parts[size_t(k)], k, lo, hi, phys_.mass, m_part_sums_.data());
          }
        });
      GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(out.parts.data(), m_part_sums_.data(),
                                         out.parts.size() * sizeof(unsigned long long), cudaMemcpyDeviceToHost, stream));
    }
    out.totals.clear();
    out.totals_max.clear();
    if (q.totals.on) {
      // sums then maxima (keys), zeroed: key 0 is below every value
      if (m_totals_.size() < size_t(kTotalSums + kTotalMaxima)) m_totals_.resize(size_t(kTotalSums + kTotalMaxima));
      GRIDSPH_CUDA_CHECK(
          cudaMemsetAsync(m_totals_.data(), 0, size_t(kTotalSums + kTotalMaxima) * sizeof(unsigned long long), stream));
      if (n_ > 0)
        launch("totals", totals_kernel<P, D>, std::min(kTotalsBlocks, blocks_for(n_, kBlock)), kBlock, stream, fluid(),
               static_cast<const int32_t*>(fstart_.data()), g_, q.totals, m_totals_.data(),
               m_totals_.data() + kTotalSums);
      totals_host_.resize(size_t(kTotalSums + kTotalMaxima));
      GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(totals_host_.data(), m_totals_.data(),
                                         totals_host_.size() * sizeof(unsigned long long), cudaMemcpyDeviceToHost,
                                         stream));
    }
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
    if (q.totals.on) {
      for (int k = 0; k < kTotalSums; ++k) out.totals.push_back(static_cast<int64_t>(totals_host_[size_t(k)]));
      for (int k = 0; k < kTotalMaxima; ++k) out.totals_max.push_back(key_value(totals_host_[size_t(kTotalSums + k)]));
    }
  }

  // The live view's frames on the device (cuda/device_frames.cuh), made on first use. A process
  // of a decomposed run hands its frames over through the host.
  DeviceFrameSource* device_frames() override {
    if (this->decomposed()) return nullptr;
    if (!frames_)
      frames_ = std::make_unique<CudaFrameSource<P, D>>([this] { return fluid(); }, b_.view(), g_, stream, cap_);
    return frames_.get();
  }

 private:
  static int bits_for(uint64_t max_value) {
    int b = 1;
    while (b < 63 && (uint64_t(1) << b) <= max_value) ++b;
    return b;
  }

  FluidView<P, D> fluid() const {
    auto f = f_.view();
    f.n = n_;
    return f;
  }

  // Room for `want` fluid particles in every per-particle buffer, keeping the first n_ of f_.
  void reserve(size_t want) {
    if (want <= cap_) return;
    const size_t cap = std::max(want, cap_ + cap_ / 2);
    Fluid grown;
    resize_fields(grown, cap);
    Fluid::visit(
        [this](auto, const auto& from, auto& to) {
          if (n_ > 0)
            GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(to.data(), from.data(), size_t(n_) * sizeof(*from.data()),
                                               cudaMemcpyDeviceToDevice, stream));
        },
        f_, grown);
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
    f_ = std::move(grown);
    resize_fields(scratch_, cap);
    for (auto* b : {&perm_, &iota_, &idx_a_, &idx_b_, &idx_c_, &inv_}) b->resize(cap);
    for (auto* b : {&flag_a_, &flag_b_, &flag_c_}) b->resize(cap);
    keys_.resize(cap);
    keys_sorted_.resize(cap);
    if (!paper_) {  // the carried state keeps its first n_ values (a decomposed run grows mid-run)
      auto grow = [this, cap](auto& buf) {
        std::remove_reference_t<decltype(buf)> to;
        to.resize(cap);
        if (n_ > 0 && buf.size() > 0)
          GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(to.data(), buf.data(), size_t(n_) * sizeof(*buf.data()),
                                             cudaMemcpyDeviceToDevice, stream));
        GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
        buf.swap(to);
      };
      grow(rho_n_);
      for (int d = 0; d < D; ++d) grow(v_n_[d]);
      for (auto* b : {&drho_, &rho_tmp_}) b->resize(cap);
      for (int d = 0; d < D; ++d) v_tmp_[d].resize(cap), grad_[d].resize(cap);
      for (auto& b : shift_g_) b.resize(cap);
    }
    size_t sort_bytes = 0, min_bytes = 0, select_bytes = 0;
    GRIDSPH_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, sort_bytes, keys_.data(), keys_sorted_.data(),
                                                       iota_.data(), perm_.data(), int(cap), 0, key_bits_, stream));
    GRIDSPH_CUDA_CHECK(cub::DeviceReduce::Min(nullptr, min_bytes, f_.dtc.data(), dt_min_.data(), int(cap), stream));
    GRIDSPH_CUDA_CHECK(cub::DeviceSelect::Flagged(nullptr, select_bytes, iota_.data(), flag_a_.data(), idx_a_.data(),
                                                  selected_.data(), int(cap), stream));
    temp_.resize(std::max<size_t>({sort_bytes, min_bytes, select_bytes, 1}));
    launch("iota", iota_kernel, blocks_for(int64_t(cap), kBlock), kBlock, stream, iota_.data(), int(cap));
    cap_ = cap;
  }

  // The host copy's count follows the device's (its values are refreshed by pull()).
  void set_count(int n) {
    n_ = n;
    resize_fields(hp_.f, size_t(n));
  }

  // Bin (the removed particles into the last bin), sort by (bin, id), record and drop the removed
  // ones, gather the kept ones into the new order, and the cell table.
  void sort() override {
    shift_fresh_ = false;  // the shift's sums are of the old order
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
    }
    if (this->exchange_ && n > 0)  // where each particle goes, for the exchange's selections (remap)
      launch("invert", invert_kernel, blocks_for(n, kBlock), kBlock, stream, static_cast<const int32_t*>(perm_.data()),
             n, inv_.data());
    auto dst = scratch_.view();
    dst.n = keep;
    if (keep > 0)
      launch("gather", gather_kernel<P, D>, blocks_for(keep, kBlock), kBlock, stream, fluid(), dst,
             static_cast<const int32_t*>(perm_.data()));
    const int32_t* const perm = perm_.data();
    if (keep > 0 && continuity()) {  // a continuity density is state: it moves with its particle
      launch("gather_rho", gather_array_kernel<Real>, blocks_for(keep, kBlock), kBlock, stream,
             static_cast<const Real*>(f_.rho.data()), scratch_.rho.data(), perm, keep);
    }
    const bool carry_v = mid_step_ || verlet(), carry_rho_n = carry_v || leapfrog_continuity();
    if (keep > 0 && carry_rho_n)  // a symplectic step's start density, Verlet's previous one, leapfrog's drho
      launch("gather_rho_n", gather_array_kernel<Real>, blocks_for(keep, kBlock), kBlock, stream,
             static_cast<const Real*>(rho_n_.data()), rho_tmp_.data(), perm, keep);
    if (keep > 0 && carry_v) {
      for (int d = 0; d < D; ++d)
        launch("gather_v_n", gather_array_kernel<Vel>, blocks_for(keep, kBlock), kBlock, stream,
               static_cast<const Vel*>(v_n_[d].data()), v_tmp_[d].data(), perm, keep);
    }
    f_.swap_fields(scratch_, kPermuted);
    if (continuity()) f_.rho.swap(scratch_.rho);
    if (carry_rho_n) rho_n_.swap(rho_tmp_);
    if (carry_v) {
      for (int d = 0; d < D; ++d) v_n_[d].swap(v_tmp_[d]);
    }
    set_count(keep);
    launch("cell_start", cell_start_kernel, blocks_for(int64_t(ncells_) + 1, kBlock), kBlock, stream,
           static_cast<const int32_t*>(f_.lin.data()), keep, ncells_, fstart_.data());
  }

  void density(double dt_prev) override {
    const int n = n_;
    if (n == 0) return;
    const auto f = fluid();
    const CellTable fc{fstart_.data()}, bc{bstart_dev_.data()};
    if (!paper_) {
      with_kernel<D, Real>(phys_.kernel, phys_.h, [&](auto kern) {
        const bool kick_rho = leapfrog_continuity() && dt_prev > 0;
        launch("scheme_density", scheme_density_kernel<P, D, decltype(kern)>, blocks_for(n, kBlockPair), kBlockPair,
               stream, f, fc, b_.view(), bc, g_, kern, st_, !continuity(),
               static_cast<const Real*>(kick_rho ? rho_n_.data() : nullptr), 0.5 * dt_prev);
      });
      if (phys_.integrator == IntegratorKind::leapfrog && dt_prev > 0)
        launch("kick", kick_kernel<P, D>, blocks_for(n, kBlock), kBlock, stream, f, 0.5 * dt_prev);
      return;
    }
    launch("density", density_kernel<P, D>, blocks_for(n, kBlockPair), kBlockPair, stream, f, fc, b_.view(), bc, g_,
           k_);
    if (dt_prev > 0) launch("kick", kick_kernel<P, D>, blocks_for(n, kBlock), kBlock, stream, f, 0.5 * dt_prev);
  }

  ForceSummary forces() override {
    const int n = n_;
    GRIDSPH_CUDA_CHECK(cudaMemsetAsync(flags_.data() + 1, 0, sizeof(int), stream));
    GradientArrays<Real, D> G;
    if (antuono()) {  // every process of a decomposed run: the ghosts' refresh is collective
      gradient_pass();
      for (int d = 0; d < D; ++d) G.d[d] = grad_[d].data();
    }
    if (dynamic_walls()) wall_pass();
    if (n > 0) {
      const CellTable fc{fstart_.data()}, bc{bstart_dev_.data()};
      if (paper_) {
        launch("force", force_kernel<P, D>, blocks_for(n, kBlockPair), kBlockPair, stream, fluid(), fc, b_.view(),
               bc, g_, k_, flags_.data() + 1);
      } else {
        with_kernel<D, Real>(phys_.kernel, phys_.h, [&](auto kern) {
          launch("scheme_force", scheme_force_kernel<P, D, decltype(kern)>, blocks_for(n, kBlockPair), kBlockPair,
                 stream, fluid(), fc, b_.view(), bc, g_, kern, st_, drho_.data(), flags_.data() + 1, G);
          // The shift's sums at the positions of the step's last force evaluation (symplectic:
          // the corrector's, at the half step), as the CPU backend's.
          if (shifting() && (phys_.integrator != IntegratorKind::symplectic || mid_step_)) {
            launch("shift_sums", shift_sums_kernel<P, D, decltype(kern)>, blocks_for(n, kBlockPair), kBlockPair,
                   stream, fluid(), fc, b_.view(), bc, g_, kern, ShiftTerms<Real, D>::make(phys_), shift_arrays());
            shift_fresh_ = true;
          }
        });
      }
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
    if (!paper_) return scheme_integrate(dt);
    if (n > 0) launch("kick_drift", kick_drift_kernel<P, D>, blocks_for(n, kBlock), kBlock, stream, fluid(), dt, g_);
    // No wait: the next begin_step's first synchronisation covers it.
  }

  // ---- the configurable scheme (as CpuSolver::scheme_integrate) --------------------------------
  bool continuity() const { return phys_.density == DensityKind::continuity; }
  bool verlet() const { return !paper_ && phys_.integrator == IntegratorKind::verlet; }
  bool antuono() const { return !paper_ && continuity() && phys_.diffusion == DiffusionKind::antuono; }
  bool shifting() const { return !paper_ && phys_.shifting != ShiftingKind::none; }
  bool dynamic_walls() const { return phys_.walls != WallKind::repulsive; }  // walls with a density to integrate (dbc, mdbc)

  // Dynamic walls, as the CPU backend's wall_pass: the first density on a run's first evaluation,
  // then the pressure and drho/dt of every wall particle.
  void wall_pass() {
    const int nb = int(hp_.nb());
    if (wall_drho_.size() < size_t(nb)) wall_drho_.resize(size_t(nb));
    if (nb == 0) return;
    const CellTable fc{fstart_.data()};
    with_kernel<D, Real>(phys_.kernel, phys_.h, [&](auto kern) {
      launch("wall_pass", wall_pass_kernel<P, D, decltype(kern)>, blocks_for(nb, kBlockPair), kBlockPair, stream,
             b_.view(), fluid(), fc, g_, kern, st_, wall_drho_.data(), !walls_ready_, phys_.walls == WallKind::mdbc,
             phys_.wall_slip == WallSlip::no_slip);
    });
    const int ni = int(this->wall_images_.size() / 2);
    if (ni > 0)
      launch("wall_images", wall_images_kernel<P, D>, blocks_for(ni, kBlock), kBlock, stream, b_.view(),
             wall_drho_.data(), static_cast<const int32_t*>(wall_images_dev_.data()), ni);
    // A wall next to a neighbour's cells: its owner's state (computed from the fluid there).
    if (this->exchange_) this->exchange_->refresh_walls(*this);
    walls_ready_ = true;
  }
  void advance_walls(const Real* rho_start, double dt) {
    const int nb = int(hp_.nb());
    if (nb > 0)
      launch("advance_walls", advance_walls_kernel<P, D>, blocks_for(nb, kBlock), kBlock, stream, b_.view(),
             rho_start, static_cast<const Real*>(wall_drho_.data()), Real(dt), st_.eos.rho0);
  }
  // Antuono's renormalised density gradient of every particle; a decomposed run's ghosts then get
  // their owners' (HaloStore::pack_derived / unpack_derived below).
  void gradient_pass() {
    const int n = n_;
    GradientArrays<Real, D> G;
    for (int d = 0; d < D; ++d) G.d[d] = grad_[d].data();
    if (n > 0)
      with_kernel<D, Real>(phys_.kernel, phys_.h, [&](auto kern) {
        launch("gradient", gradient_kernel<P, D, decltype(kern)>, blocks_for(n, kBlockPair), kBlockPair, stream,
               fluid(), CellTable{fstart_.data()}, g_, kern, st_.mass, G);
      });
    if (this->exchange_) this->exchange_->refresh_derived(*this);
  }
  bool leapfrog_continuity() const {
    return !paper_ && phys_.integrator == IntegratorKind::leapfrog && continuity();
  }
  // The shift after the step's drift (every integrator's last position update), as the CPU's.
  void shift_positions(double dt) {
    if (!shifting() || n_ == 0) return;
    if (!shift_fresh_) throw std::logic_error("particle shifting: no concentration gradient of this step's order");
    launch("shift", shift_kernel<P, D>, blocks_for(n_, kBlock), kBlock, stream, fluid(), shift_arrays(),
           ShiftTerms<Real, D>::make(phys_).coef_h, dt, g_);
  }
  ShiftArrays<Real, D> shift_arrays() {
    ShiftArrays<Real, D> sa;
    for (int d = 0; d < D; ++d) sa.d[d] = shift_g_[d].data();
    for (int e = 0; e < D * D; ++e) sa.gv[e] = shift_g_[D + e].data();
    return sa;
  }
  void copy_to_old() {
    const size_t n = size_t(n_);
    if (n == 0) return;
    GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(rho_n_.data(), f_.rho.data(), n * sizeof(Real), cudaMemcpyDeviceToDevice, stream));
    for (int d = 0; d < D; ++d)
      GRIDSPH_CUDA_CHECK(
          cudaMemcpyAsync(v_n_[d].data(), f_.v[d].data(), n * sizeof(Vel), cudaMemcpyDeviceToDevice, stream));
  }
  // Leapfrog's last drho/dt, Verlet's previous-step velocity and density and its step count in the
  // checkpoint (as the CPU's).
  void save_extra(std::ostream& out, const typename Base::ExtraRows& rows) const override {
    const size_t n = size_t(n_);
    std::vector<Vel> v;
    std::vector<Real> r;
    if (leapfrog_continuity()) {  // the last drho/dt
      download(r, rho_n_, n, stream);
      GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
      this->put_array(out, r.data(), n, rows);
    }
    if (!verlet()) return;
    for (int d = 0; d < D; ++d) {
      download(v, v_n_[d], n, stream);
      GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
      this->put_array(out, v.data(), n, rows);
    }
    download(r, rho_n_, n, stream);
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
    this->put_array(out, r.data(), n, rows);
    const uint64_t count = verlet_count_;
    this->put_array(out, &count, 1, typename Base::ExtraRows{});
  }
  void load_extra(std::istream& in, const typename Base::ExtraRows& rows) override {
    walls_ready_ = true;  // a dynamic wall's density came with the boundary fields
    std::vector<Vel> v;
    std::vector<Real> r;
    if (leapfrog_continuity()) {
      this->get_array(in, r, rows, "leapfrog drho");
      upload(rho_n_, r, stream);
      GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
    }
    if (!verlet()) return;
    for (int d = 0; d < D; ++d) {
      this->get_array(in, v, rows, "verlet v_old");
      upload(v_n_[d], v, stream);
      GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
    }
    this->get_array(in, r, rows, "verlet rho_old");
    upload(rho_n_, r, stream);
    verlet_count_ = this->get_count(in, "verlet step");
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
  }
  // The state beyond the field list that a particle takes along wherever it goes (the sort, a
  // compaction, a move to another process), as the CPU backend's: fn(array, its scratch twin).
  template <class Fn>
  void for_each_carried(Fn&& fn) {
    const bool start = mid_step_ || verlet();
    if (start) {
      for (int d = 0; d < D; ++d) fn(v_n_[d], v_tmp_[d]);
    }
    if (start || leapfrog_continuity()) fn(rho_n_, rho_tmp_);
  }
  VelArrays<P, D> v_n() const {
    VelArrays<P, D> v;
    for (int d = 0; d < D; ++d) v.d[d] = v_n_[d].data();
    return v;
  }
  void scheme_integrate(double dt) {
    Real* const drho = continuity() ? drho_.data() : nullptr;
    if (phys_.integrator == IntegratorKind::leapfrog) {
      if (n_ > 0)
        launch("scheme_leapfrog", scheme_leapfrog_kernel<P, D>, blocks_for(n_, kBlock), kBlock, stream, fluid(),
               static_cast<const Real*>(drho), rho_n_.data(), dt, g_);
      shift_positions(dt);
      if (dynamic_walls()) advance_walls(b_.rho.data(), dt);  // forward Euler
      return;
    }
    if (verlet()) {
      const bool euler = verlet_count_ % uint64_t(std::max(phys_.verlet_every, 1)) == 0;
      if (n_ > 0)
        launch("verlet", verlet_kernel<P, D>, blocks_for(n_, kBlock), kBlock, stream, fluid(), v_n(), rho_n_.data(),
               static_cast<const Real*>(drho), dt, euler, g_);
      shift_positions(dt);
      if (dynamic_walls()) advance_walls(b_.rho.data(), dt);  // forward Euler
      ++verlet_count_;
      return;
    }
    if (n_ > 0)
      launch("symplectic_predict", symplectic_predict_kernel<P, D>, blocks_for(n_, kBlock), kBlock, stream, fluid(),
             v_n(), rho_n_.data(), static_cast<const Real*>(drho), dt, g_);
    if (dynamic_walls() && hp_.nb() > 0) {  // the walls' midpoint rule, as the CPU backend's
      if (wall_rho_n_.size() < hp_.nb()) wall_rho_n_.resize(hp_.nb());
      GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(wall_rho_n_.data(), b_.rho.data(), hp_.nb() * sizeof(Real),
                                         cudaMemcpyDeviceToDevice, stream));
      advance_walls(wall_rho_n_.data(), 0.5 * dt);
    }
    this->clock_->mark(Phase::integrate);
    mid_step_ = true;  // the start values move with their particles (sort, migration)
    this->evaluate(0.0);
    mid_step_ = false;
    if (n_ > 0)
      launch("symplectic_correct", symplectic_correct_kernel<P, D>, blocks_for(n_, kBlock), kBlock, stream, fluid(),
             v_n(), static_cast<const Real*>(rho_n_.data()), static_cast<const Real*>(continuity() ? drho_.data() : nullptr),
             dt, g_);
    shift_positions(dt);
    if (dynamic_walls()) advance_walls(wall_rho_n_.data(), dt);
  }

  void pull(unsigned flags) const override {
    Fluid::visit(
        [this, flags](auto tag, auto& host, const auto& dev) {
          if (tag.flags & flags) download(host, dev, size_t(n_), stream);
        },
        hp_.f, f_);
    if (phys_.walls != WallKind::repulsive && (flags & (kSaved | kSnapshot))) {
      // a dynamic wall's density, pressure and (mdbc) velocity change on the device
      download(hp_.b.rho, b_.rho, hp_.nb(), stream);
      download(hp_.b.p, b_.p, hp_.nb(), stream);
      for (int d = 0; d < D; ++d) download(hp_.b.v[d], b_.v[d], hp_.nb(), stream);
    }
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
  }
  void push() override {
    reserve(hp_.nf());
    n_ = int(hp_.nf());
    Fluid::visit([this](auto, const auto& host, auto& dev) { upload(dev, host, stream); }, hp_.f, f_);
    push_grid();
  }
  // The boundary particles and the cell tables (they change with a regrid).
  void push_grid() {
    resize_fields(b_, hp_.nb());
    Boundary::visit([this](auto, const auto& host, auto& dev) { upload(dev, host, stream); }, hp_.b, b_);
    if (fstart_.size() != size_t(ncells_) + 1) fstart_.resize(size_t(ncells_) + 1);
    if (bstart_dev_.size() != size_t(ncells_) + 1) bstart_dev_.resize(size_t(ncells_) + 1);
    upload(bstart_dev_, bstart_, stream);
    if (wall_images_dev_.size() != this->wall_images_.size()) wall_images_dev_.resize(this->wall_images_.size());
    if (!this->wall_images_.empty()) upload(wall_images_dev_, this->wall_images_, stream);
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
  }
  void regridded() override {
    key_bits_ = id_bits_ + bits_for(uint64_t(ncells_));
    size_t sort_bytes = 0;
    GRIDSPH_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, sort_bytes, keys_.data(), keys_sorted_.data(),
                                                       iota_.data(), perm_.data(), int(cap_), 0, key_bits_, stream));
    if (sort_bytes > temp_.size()) temp_.resize(sort_bytes);
    push_grid();
  }

  double scratch_bytes() const override {
    // The room beyond n_ in the fields, the reorder scratch (a second copy of every field), the
    // permutation, the sort's index input, its keys in and out, the halo store's flags, indices
    // and inverse permutation, and CUB's temporary.
    const double fields = Fluid::bytes_per_particle();
    const double per_slot = fields + 4 * 6 + 8 * 2 + 3;
    return fields * double(cap_ - size_t(n_)) + per_slot * double(cap_) + double(temp_.bytes()) +
           double(packed_.bytes());
  }

  // ---- HaloStore: a decomposed run's exchange, selected and packed on the device -------------
  // Indices of the particles whose flag is set, into `out`; returns how many (a synchronisation).
  int select(const DeviceBuffer<uint8_t>& flag, int n, DeviceBuffer<int32_t>& out) const {
    if (n == 0) return 0;
    size_t bytes = temp_.size();
    GRIDSPH_CUDA_CHECK(cub::DeviceSelect::Flagged(temp_.data(), bytes, iota_.data(), flag.data(), out.data(),
                                                  selected_.data(), n, stream));
    GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(&pinned->selected, selected_.data(), sizeof(int), cudaMemcpyDeviceToHost, stream));
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
    return pinned->selected;
  }
  static size_t packed_bytes(size_t count, unsigned flags) {
    double per = 0;
    Fluid probe;
    Fluid::visit(
        [&per, flags](auto tag, auto& buf) {
          if (tag.flags & flags) per += double(sizeof(typename std::decay_t<decltype(buf)>::value_type));
        },
        probe);
    return count * size_t(per);
  }
  // out <- the fields of `flags` of the particles idx[0 .. count) (device indices).
  void pack_device(const DeviceBuffer<int32_t>& idx, int count, unsigned flags, PackedParticles& out) {
    out.flags = flags;
    out.count = size_t(count);
    const size_t bytes = packed_bytes(size_t(count), flags);
    out.bytes.resize(bytes);
    if (count == 0) return;
    if (packed_.size() < bytes) packed_.resize(bytes + bytes / 2);
    launch("pack", pack_kernel<P, D>, blocks_for(count, kBlock), kBlock, stream, fluid(),
           static_cast<const int32_t*>(idx.data()), count, flags, packed_.data());
    unsigned char* host = staging_.room(bytes);
    GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(host, packed_.data(), bytes, cudaMemcpyDeviceToHost, stream));
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
    std::memcpy(out.bytes.data(), host, bytes);
  }
  // The particles idx[0 .. in.count) <- in (device indices).
  void unpack_device(const int32_t* idx, const PackedParticles& in) {
    if (in.count == 0) return;
    const size_t bytes = in.bytes.size();
    if (packed_.size() < bytes) packed_.resize(bytes + bytes / 2);
    unsigned char* host = staging_.room(bytes);
    std::memcpy(host, in.bytes.data(), bytes);
    GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(packed_.data(), host, bytes, cudaMemcpyHostToDevice, stream));
    launch("unpack", unpack_kernel<P, D>, blocks_for(int64_t(in.count), kBlock), kBlock, stream, fluid(), idx,
           int(in.count), in.flags, static_cast<const unsigned char*>(packed_.data()));
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));  // the staging area is reused at once
  }
  // Keeps the particles idx[0 .. count) in that order (every field).
  void compact(const DeviceBuffer<int32_t>& idx, int count) {
    auto dst = scratch_.view();
    dst.n = count;
    if (count > 0)
      launch("compact", gather_fields_kernel<P, D>, blocks_for(count, kBlock), kBlock, stream, fluid(), dst,
             static_cast<const int32_t*>(idx.data()), count, ~0u);
    f_.swap_fields(scratch_, 0);
    for_each_carried([&](auto& buf, auto& tmp) {
      using T = std::remove_reference_t<decltype(*buf.data())>;
      if (count > 0)
        launch("compact_carried", gather_array_kernel<T>, blocks_for(count, kBlock), kBlock, stream,
               static_cast<const T*>(buf.data()), tmp.data(), static_cast<const int32_t*>(idx.data()), count);
      buf.swap(tmp);
    });
    set_count(count);
  }
  void upload_indices(const std::vector<int32_t>& idx, DeviceBuffer<int32_t>& to) const {
    if (!idx.empty())
      GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(to.data(), idx.data(), idx.size() * sizeof(int32_t), cudaMemcpyHostToDevice,
                                         stream));
  }

  // The carried rows of the particles idx[0 .. count) (device indices), appended to bytes.
  void append_carried(const DeviceBuffer<int32_t>& idx, int count, std::vector<unsigned char>& bytes) {
    for_each_carried([&](auto& buf, auto& tmp) {
      using T = std::remove_reference_t<decltype(*buf.data())>;
      if (count == 0) return;
      launch("pack_carried", gather_array_kernel<T>, blocks_for(count, kBlock), kBlock, stream,
             static_cast<const T*>(buf.data()), tmp.data(), static_cast<const int32_t*>(idx.data()), count);
      const size_t at = bytes.size();
      bytes.resize(at + size_t(count) * sizeof(T));
      GRIDSPH_CUDA_CHECK(
          cudaMemcpyAsync(bytes.data() + at, tmp.data(), size_t(count) * sizeof(T), cudaMemcpyDeviceToHost, stream));
      GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
    });
  }
  void drop_ghosts_and_lost() override {
    const int n = n_;
    if (n == 0) return;
    launch("classify_drop", classify_drop_kernel<P, D>, blocks_for(n, kBlock), kBlock, stream, fluid(), g_,
           this->rho_min_, this->rho_max_, int32_t(ncells_), flag_a_.data(), flag_b_.data());
    const int lost = select(flag_b_, n, idx_b_);
    if (lost > 0) {  // rare: record them from the host copy
      pull(kSnapshot);
      std::vector<int32_t> which;
      download(which, idx_b_, size_t(lost), stream);
      GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
      this->record_lost(which.data(), which.size());
    }
    const int kept = select(flag_a_, n, idx_a_);
    if (kept != n) compact(idx_a_, kept);
    this->ghosts_ = 0;
  }
  void take_outside(int axis, int lo, int hi, PackedParticles& below, PackedParticles& above) override {
    const int n = n_;
    if (n > 0)
      launch("classify_axis", classify_axis_kernel<P, D>, blocks_for(n, kBlock), kBlock, stream, fluid(), g_, axis, lo,
             hi, flag_a_.data(), flag_b_.data(), flag_c_.data());
    const int nb = select(flag_b_, n, idx_b_), na = select(flag_c_, n, idx_c_);
    pack_device(idx_b_, nb, kSaved, below);
    pack_device(idx_c_, na, kSaved, above);
    append_carried(idx_b_, nb, below.bytes);  // after the fields: what else the particle carries
    append_carried(idx_c_, na, above.bytes);
    const int kept = select(flag_a_, n, idx_a_);
    if (kept != n) compact(idx_a_, kept);
  }
  void append(const PackedParticles& in, bool ghost, ParticleSelection* slots) override {
    const int n0 = n_, count = int(in.count);
    reserve(size_t(n0 + count));
    set_count(n0 + count);
    if (count > 0) {
      launch("append_init", append_init_kernel<P, D>, blocks_for(count, kBlock), kBlock, stream, fluid(), n0, count,
             Real(this->rho0_), uint8_t(ghost ? 1 : 0));
      unpack_device(iota_.data() + n0, in);  // iota_: 0, 1, 2, ...: the slots n0 .. n0 + count
    }
    size_t at = packed_bytes(in.count, in.flags);
    if (!ghost)  // a ghost's carried rows stay unused (it is dropped at the next exchange)
      for_each_carried([&](auto& buf, auto&) {
        const size_t bytes = size_t(count) * sizeof(*buf.data());
        if (at + bytes > in.bytes.size())
          throw std::runtime_error("halo exchange: a moving particle's message is shorter than this scheme's state");
        if (bytes > 0)
          GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(buf.data() + n0, in.bytes.data() + at, bytes, cudaMemcpyHostToDevice, stream));
        at += bytes;
      });
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
    if (at != in.bytes.size())
      throw std::runtime_error("halo exchange: a message holds more than this scheme's particles carry");
    if (ghost) this->ghosts_ += size_t(count);
    if (slots) {
      slots->index.resize(size_t(count));
      for (int k = 0; k < count; ++k) slots->index[size_t(k)] = n0 + k;
    }
  }
  void pack_layer(int axis, int layer, unsigned flags, PackedParticles& out, ParticleSelection& sel) override {
    const int n = n_;
    if (n > 0)
      launch("layer", layer_kernel<P, D>, blocks_for(n, kBlock), kBlock, stream, fluid(), g_, axis, layer,
             flag_a_.data());
    const int count = select(flag_a_, n, idx_a_);
    download(sel.index, idx_a_, size_t(count), stream);
    pack_device(idx_a_, count, flags, out);  // synchronises, so sel.index is complete too
  }
  void pack(const ParticleSelection& sel, unsigned flags, PackedParticles& out) override {
    upload_indices(sel.index, idx_a_);
    pack_device(idx_a_, int(sel.index.size()), flags, out);
  }
  void unpack(const ParticleSelection& sel, const PackedParticles& in) override {
    upload_indices(sel.index, idx_a_);
    unpack_device(idx_a_.data(), in);
  }
  void remap(ParticleSelection& sel) const override {
    const int count = int(sel.index.size());
    if (count == 0) return;
    upload_indices(sel.index, idx_c_);
    launch("remap", remap_kernel, blocks_for(count, kBlock), kBlock, stream, static_cast<const int32_t*>(inv_.data()),
           idx_c_.data(), count);
    GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(sel.index.data(), idx_c_.data(), size_t(count) * sizeof(int32_t),
                                       cudaMemcpyDeviceToHost, stream));
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
  }
  // The force kernel reads a neighbour's density and pressure, both received: nothing to derive.
  void ghosts_refreshed() override {}
  void pack_derived(const ParticleSelection& sel, PackedParticles& out) override {
    HaloStore::pack_derived(sel, out);  // the empty message of sel.index.size() particles
    const int count = int(sel.index.size());
    if (!antuono() || count == 0) return;
    upload_indices(sel.index, idx_a_);
    out.bytes.resize(size_t(D) * size_t(count) * sizeof(Real));
    for (int d = 0; d < D; ++d) {
      launch("pack_derived", gather_array_kernel<Real>, blocks_for(count, kBlock), kBlock, stream,
             static_cast<const Real*>(grad_[d].data()), rho_tmp_.data(), static_cast<const int32_t*>(idx_a_.data()),
             count);
      GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(out.bytes.data() + size_t(d) * size_t(count) * sizeof(Real), rho_tmp_.data(),
                                         size_t(count) * sizeof(Real), cudaMemcpyDeviceToHost, stream));
    }
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
  }
  // Dynamic walls next to a cut (HaloStore::pack_walls): their state gathered on the device as
  // doubles and sent through the host; the ids come from the host arrays (walls never move).
  void pack_walls(const ParticleSelection& sel, PackedParticles& out) const override {
    const int n = int(sel.index.size());
    std::vector<double> v(size_t(n) * this->kWallValues);
    if (n > 0) {
      stage_wall_indices(sel);
      size_t block = 0;
      auto gather = [&](const auto* src) {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(src)>>;
        launch("pack_walls", gather_as_double_kernel<T>, blocks_for(n, kBlock), kBlock, stream, src,
               wall_values_.data() + block++ * size_t(n), static_cast<const int32_t*>(wall_index_.data()), n);
      };
      gather(static_cast<const Real*>(b_.rho.data()));
      gather(static_cast<const Real*>(b_.p.data()));
      gather(static_cast<const Real*>(wall_drho_.data()));
      for (int d = 0; d < D; ++d) gather(static_cast<const Vel*>(b_.v[d].data()));
      GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(v.data(), wall_values_.data(), v.size() * sizeof(double),
                                         cudaMemcpyDeviceToHost, stream));
      GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
    }
    this->wall_message(sel, v, out);
  }
  void unpack_walls(const ParticleSelection& sel, const PackedParticles& in) override {
    const std::vector<double> v = this->wall_message_values(sel, in);
    const int n = int(sel.index.size());
    if (n == 0) return;
    stage_wall_indices(sel);
    GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(wall_values_.data(), v.data(), v.size() * sizeof(double), cudaMemcpyHostToDevice,
                                       stream));
    size_t block = 0;
    auto scatter = [&](auto* dst) {
      using T = std::remove_pointer_t<decltype(dst)>;
      launch("unpack_walls", scatter_from_double_kernel<T>, blocks_for(n, kBlock), kBlock, stream,
             static_cast<const double*>(wall_values_.data()) + block++ * size_t(n), dst,
             static_cast<const int32_t*>(wall_index_.data()), n);
    };
    scatter(b_.rho.data());
    scatter(b_.p.data());
    scatter(wall_drho_.data());
    for (int d = 0; d < D; ++d) scatter(b_.v[d].data());
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
  }
  // The selection's indices on the device, and room for its values.
  void stage_wall_indices(const ParticleSelection& sel) const {
    const size_t n = sel.index.size();
    if (wall_index_.size() < n) wall_index_.resize(n);
    if (wall_values_.size() < n * this->kWallValues) wall_values_.resize(n * this->kWallValues);
    GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(wall_index_.data(), sel.index.data(), n * sizeof(int32_t), cudaMemcpyHostToDevice,
                                       stream));
  }

  void unpack_derived(const ParticleSelection& sel, const PackedParticles& in) override {
    const int count = int(sel.index.size());
    if (!antuono() || count == 0) return;
    if (in.bytes.size() != size_t(D) * size_t(count) * sizeof(Real))
      throw std::runtime_error("halo exchange: a message of derived values has the wrong length");
    upload_indices(sel.index, idx_a_);
    for (int d = 0; d < D; ++d) {
      GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(rho_tmp_.data(), in.bytes.data() + size_t(d) * size_t(count) * sizeof(Real),
                                         size_t(count) * sizeof(Real), cudaMemcpyHostToDevice, stream));
      launch("unpack_derived", scatter_array_kernel<Real>, blocks_for(count, kBlock), kBlock, stream,
             static_cast<const Real*>(rho_tmp_.data()), grad_[d].data(), static_cast<const int32_t*>(idx_a_.data()),
             count);
    }
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream));
  }

  int id_bits_ = 1, key_bits_ = 2;
  int n_ = 0;       // fluid particles here (the arrays' first n_ entries)
  size_t cap_ = 0;  // room in every per-particle buffer
  Fluid f_, scratch_;
  Boundary b_;
  DeviceBuffer<int32_t> perm_, iota_, fstart_, bstart_dev_, flags_, selected_;
  DeviceBuffer<int32_t> wall_images_dev_;  // periodic axes: the wall images' pairs (SolverBase::wall_images_)
  // The halo store's selections: flags, the indices they select, the sort's inverse.
  DeviceBuffer<uint8_t> flag_a_, flag_b_, flag_c_;
  mutable DeviceBuffer<int32_t> idx_a_, idx_b_, idx_c_;
  DeviceBuffer<int32_t> inv_;
  DeviceBuffer<unsigned char> packed_;  // particles in transit, on the device
  PinnedBuffer staging_;                // ... and on their way to or from the host
  DeviceBuffer<uint64_t> keys_, keys_sorted_;
  DeviceBuffer<Real> dt_min_;
  DeviceBuffer<unsigned char> temp_;  // CUB temporary storage (sort and reduction)
  // The configurable scheme (unused by the paper's).
  bool paper_;
  PhysicsParams phys_;
  SchemeTerms<Real, D> st_;
  bool mid_step_ = false;                  // between a symplectic predictor and corrector
  uint64_t verlet_count_ = 0;              // Verlet steps done (an Euler step every verlet_every)
  DeviceBuffer<Real> drho_, rho_n_, rho_tmp_;  // drho/dt; a symplectic step's start density, its reorder copy
  DeviceBuffer<Vel> v_n_[D], v_tmp_[D];        // and start velocity
  DeviceBuffer<Real> grad_[D];                 // Antuono's renormalised density gradient, per axis
  DeviceBuffer<Real> shift_g_[D + D * D];      // shifting: grad C per axis (0 at the free surface), grad v, this step
  bool shift_fresh_ = false;                   // shift_g_ is of the particles' present order
  mutable DeviceBuffer<int32_t> wall_index_;  // dynamic walls next to a cut: a selection, and its values in transit
  mutable DeviceBuffer<double> wall_values_;
  DeviceBuffer<Real> wall_drho_, wall_rho_n_;  // dynamic walls: drho/dt; the density at a symplectic step's start
  bool walls_ready_ = false;                   // dynamic walls: their first density has been set
  // Measurements: the query's points, and the sums of its points, gates and parts (grown on demand, kept).
  DeviceBuffer<double> m_points_, m_point_sums_;
  DeviceBuffer<unsigned long long> m_gate_sums_, m_part_sums_, m_totals_;
  std::vector<unsigned long long> totals_host_;  // the totals' sums and maxima, copied back
  std::unique_ptr<CudaFrameSource<P, D>> frames_;  // last: it goes first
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
