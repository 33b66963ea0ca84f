#include "cpu/cpu_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "core/constants.hpp"
#include "core/integrate.hpp"
#include "core/interaction.hpp"
#include "core/fluid_totals.hpp"
#include "core/measure_sums.hpp"
#include "core/wall_force_sums.hpp"
#include "cpu/cell_sort.hpp"
#include "core/policy_list.hpp"
#include "cpu/half_stencil.hpp"
#include "cpu/scheme_half.hpp"
#include "cpu/shift_half.hpp"
#include "core/physics/dynamic_walls.hpp"
#include "core/physics/kernel_list.hpp"
#include "core/physics/shifting.hpp"
#include "model/precision_names.hpp"
#include "particles/host_packing.hpp"
#include "particles/solver_base.hpp"

namespace gridsph {
namespace {

template <class P, int D>
class CpuSolver final : public SolverBase<P, D> {
  using Base = SolverBase<P, D>;
  using Real = typename P::Real;
  using Vel = typename P::Vel;
  using Base::g_, Base::k_, Base::hp_, Base::bstart_, Base::ncells_;

 public:
  explicit CpuSolver(const SolverSetup& s)
      : Base(s, std::make_unique<HostPhaseClock>()),
        paper_(s.physics.paper_scheme()),
        phys_(s.physics),
        st_(SchemeTerms<Real, D>::make(s.physics)) {
    threads_ = s.threads > 0 ? s.threads : omp_get_max_threads();
    part_.set_threads(threads_);
    if (leapfrog_continuity()) rho_n_.assign(size_t(hp_.nf()), Real(0));  // no drho/dt before the first step
    if (verlet()) {  // the previous step's values start as the initial ones (the first step is an Euler step)
      const auto f = hp_.fluid_view();
      rho_n_.assign(f.rho, f.rho + f.n);
      for (int d = 0; d < D; ++d) v_n_[d].assign(f.v[d], f.v[d] + f.n);
    }
  }

  std::string backend() const override { return "cpu"; }

  // The points in parallel (each one's sum in its fixed neighbour order), the gates' and wall
  // parts' integer sums per thread, added in any order: the same result for any thread count.
  void measure(const MeasureQuery& q, MeasureSums& out) override {
    const auto f = hp_.fluid_view();
    const int n_points = int(q.n_points());
    out.points.assign(size_t(n_points) * kPointSums, 0.0);
    out.gates.assign(q.gates.size() * kGateSums, 0);
    const double mass = phys_.mass;
    const CellBox<D> own = this->own_;
    with_kernel<D, Real>(phys_.kernel, phys_.h, [&](auto kern) {
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 4)
      for (int k = 0; k < n_points; ++k)
        point_sums<P, D>(f, fstart_.data(), g_, own, kern, mass, &q.points[size_t(3 * k)],
                         &out.points[size_t(k) * kPointSums]);
    });
    out.parts.assign(q.parts.size() * kPartSums, 0);
    out.totals.clear();
    out.totals_max.clear();
    const int32_t* const fs = fstart_.data();
    // The gates and the wall parts visit only the particles of the cells around them, row by row
    // of their cell box; the integer sums make the rows' order irrelevant.
    for (size_t k = 0; k < q.gates.size(); ++k) {
      Vec<D, int32_t> lo, hi;
      if (!gate_cells<D>(q.gates[k], g_, lo, hi)) continue;
      const int64_t rows = rows_in_cells<D>(lo, hi);
      int64_t vol = 0, mass_flow = 0;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(+ : vol, mass_flow)
      for (int64_t r = 0; r < rows; ++r)
        for_each_in_cells<D>(g_, fs, lo, hi, r, [&](int i) {
          gate_contribution<P, D>(f, i, g_, q.gates[k], 0, mass, [&](int slot, int64_t v) { (slot ? mass_flow : vol) += v; });
        });
      out.gates[kGateSums * k] = vol, out.gates[kGateSums * k + 1] = mass_flow;
    }
    if (q.totals.on) totals(q.totals, out);
    if (q.parts.empty()) return;
    const auto b = hp_.boundary_view();
    const int32_t* const bs = bstart_.data();
    with_kernel<D, Real>(phys_.kernel, phys_.h, [&](auto kern) {
      for (size_t k = 0; k < q.parts.size(); ++k) {
        Vec<D, int32_t> lo, hi;
        if (!part_cells<D>(q.parts[k], g_, lo, hi)) continue;
        const int64_t rows = rows_in_cells<D>(lo, hi);
        int64_t sum[kPartSums] = {};
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(+ : sum[:kPartSums])
        for (int64_t r = 0; r < rows; ++r)
          for_each_in_cells<D>(g_, fs, lo, hi, r, [&](int i) {
            wall_force_contribution<P, D>(i, f, b, bs, g_, kern, k_, st_, paper_ ? 1 : 0, q.parts[k], 0, mass,
                                          [&](int slot, int64_t v) { sum[slot] += v; });
          });
        for (int j = 0; j < kPartSums; ++j) out.parts[kPartSums * k + size_t(j)] = sum[j];
      }
    });
  }

 private:
  // The fluid's totals (core/fluid_totals.hpp): integer sums and maxima, the same in any order.
  void totals(const FluidTotals& q, MeasureSums& out) const {
    const auto f = hp_.fluid_view();
    const int32_t* const fs = fstart_.data();
    int64_t sum[kTotalSums] = {};
    double front = -std::numeric_limits<double>::infinity(), top = front;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(+ : sum[:kTotalSums]) \
    reduction(max : front, top)
    for (int i = 0; i < f.n; ++i)
      totals_contribution<P, D>(
          f, fs, g_, q, i, [&](int k, double v) { (k ? top : front) = std::max(k ? top : front, v); },
          [&](int k, int64_t v) { sum[k] += v; });
    out.totals.assign(sum, sum + kTotalSums);
    out.totals_max = {front, top};
  }

  // Bins the fluid particles (the key pass of the sort; the lost ones into the last bin),
  // orders each cell by id, records and drops the lost particles, and reorders every permuted
  // field in one gather pass into the shadow arrays, which then swap places with the live ones.
  // rho and the density accumulators are zeroed in the same pass. The threads' shares of the
  // step (thread_partition.hpp) are set here, from the new cell table and the last step's times.
  void sort() override {
    shift_fresh_ = false;  // the shift's sums are of the old order
    const auto f = hp_.fluid_view();
    const GridFrame<D> g = g_;
    const Real lo = this->rho_min_, hi = this->rho_max_;
    const int32_t lost_bin = ncells_;
    part_.update();
    sorter_.sort_keyed([f, g, lo, hi, lost_bin](int i) { return bin_of<P, D>(f, i, g, lo, hi, lost_bin); }, f.lin,
                       f.n, ncells_ + 1, threads_, fstart_, perm_, &part_.bounds());
    const int64_t per_layer = g_.cells_per_layer();
    part_.split(fstart_.data(), per_layer, g_.n[D - 1]);
    CellSorter::order_bins_by(f.id, fstart_, perm_, ncells_, ncells_ + 1);  // the lost particles' bin
    const int n = fstart_[size_t(ncells_)];  // the particles kept
    if (n < f.n) this->record_lost(perm_.data() + n, size_t(f.n - n));
    resize_fields(shadow_, size_t(n), kPermuted);
    rho_prev_.resize(size_t(n));
    Real* const rho_prev = rho_prev_.data();
    // A continuity density is state: it moves with its particle (into the shadow copy's rho). In
    // the middle of a symplectic step the step's start values move too.
    const bool carry_rho = continuity();
    if (carry_rho) shadow_.rho.resize(size_t(n));
    Real* const rho_to = carry_rho ? shadow_.rho.data() : nullptr;
    const bool carry_start = mid_step_ || verlet();
    const bool carry_drho = leapfrog_continuity();  // rho_n_ holds the last drho/dt there
    if (carry_start || carry_drho) rho_n_tmp_.resize(size_t(n));
    if (carry_start) {
      for (int d = 0; d < D; ++d) v_n_tmp_[d].resize(size_t(n));
    }
    const int32_t* const perm = perm_.data();
    const auto dst = shadow_.view();
    // A share's bins hold exactly its particles: each thread orders its bins, then gathers them.
    cpu::for_each_share(part_, [&](int t) {
      CellSorter::order_bins_by(f.id, fstart_, perm_, int(part_.layer_begin(t) * per_layer),
                                int(part_.layer_begin(t + 1) * per_layer));
      for (int k = part_.first(t); k < part_.first(t + 1); ++k) {
        const int32_t i = perm[k];
        for_each_fluid_field<P, D>(
            [k, i](auto tag, auto* to, auto* from) {
              if constexpr (decltype(tag)::flags & kPermuted) to[k] = from[i];
            },
            dst, f);
        if (carry_rho) rho_to[k] = f.rho[i];
        else f.rho[k] = Real(0);  // not carried: the density sums accumulate from zero
        rho_prev[k] = Real(0);
        if (carry_start || carry_drho) rho_n_tmp_[size_t(k)] = rho_n_[size_t(i)];
        if (carry_start) {
          for (int d = 0; d < D; ++d) v_n_tmp_[d][size_t(k)] = v_n_[d][size_t(i)];
        }
      }
    });
    hp_.f.swap_fields(shadow_, kPermuted);
    if (carry_rho) hp_.f.rho.swap(shadow_.rho);
    if (carry_start || carry_drho) rho_n_.swap(rho_n_tmp_);
    if (carry_start) {
      for (int d = 0; d < D; ++d) v_n_[d].swap(v_n_tmp_[d]);
    }
    if (n < f.n) resize_fields(hp_.f, size_t(n));  // the removed particles' slots
    if (this->exchange_) {  // where each particle went, for the exchange's selections (remap)
      inv_perm_.assign(size_t(f.n), -1);
      for (int k = 0; k < n; ++k) inv_perm_[size_t(perm[k])] = k;
    }
    // p and dtc are recomputed from positions every step: no need to carry them along.
  }

  // The symmetric sums (half_stencil.hpp) into rho and rho_prev_, then per particle the mass and
  // self term, the EOS, p / rho^2, the sound speed and the first half kick (the kick touches only
  // v_i, which the density pass does not read). The force accumulators are zeroed there for the
  // force sums that follow.
  void density(double dt_prev) override {
    if (!paper_) return scheme_density(dt_prev);
    const auto f = hp_.fluid_view();
    const auto b = hp_.boundary_view();
    const int n = f.n;
    for (auto* v : {&pr_, &c_, &mu_prev_}) v->resize(size_t(n));
    for (int d = 0; d < D; ++d) a_prev_[d].resize(size_t(n));
    Real* const pr = pr_.data();
    Real* const c = c_.data();
    Real* const rho_prev = rho_prev_.data();
    Real* const mu_prev = mu_prev_.data();
    Real* a_prev[D];
    for (int d = 0; d < D; ++d) a_prev[d] = a_prev_[d].data();
    const cpu::Split<Real> rho_sum{f.rho, rho_prev};
    const double half_dt = dt_prev > 0 ? 0.5 * dt_prev : 0.0;
    const Real w0 = k_.kernel.w(Real(0));
    const auto k = k_;
    const int32_t* const ws = wall_start();
    // The sums, then the per-particle part after a barrier (a particle's sum is complete only
    // when the previous layer's pass is done too), in one parallel region.
    auto sums = [&](int t) {
      cpu::for_share_layers<D>(g_, fstart_.data(), ws, part_, t, [&](int i, const auto& rows) {
        cpu::density_half<P, D>(i, rows, f, rho_sum, b, g_, k_);
      });
    };
    auto finish = [&](int t) {
      for (int i = part_.first(t); i < part_.first(t + 1); ++i) {
        const Real rho = k.mass * (w0 + (f.rho[i] + rho_prev[i]));
        const Real p = k.eos.pressure(rho);
        f.rho[i] = rho;
        f.p[i] = p;
        pr[i] = pressure_term(rho, p);
        c[i] = k.eos.sound_speed(rho);
        if (half_dt > 0 && !f.ghost[i]) kick<P, D>(i, f, half_dt);  // a ghost's velocity comes from its owner
        for (int d = 0; d < D; ++d) f.a[d][i] = a_prev[d][i] = Real(0);
        f.dtc[i] = mu_prev[i] = Real(0);
      }
    };
    cpu::for_each_share(part_, sums, finish);
  }

  // The symmetric sums into a + a_prev_ (acceleration) and dtc + mu_prev_ (largest |mu_ij|), then
  // gravity and the time-step bound per particle.
  ForceSummary forces() override {
    if (!paper_) return scheme_forces();
    const auto f = hp_.fluid_view();
    const auto b = hp_.boundary_view();
    const Real* const pr = pr_.data();
    const Real* const c = c_.data();
    Real* const mu_prev = mu_prev_.data();
    Real* a_prev[D];
    for (int d = 0; d < D; ++d) a_prev[d] = a_prev_[d].data();
    cpu::Split<Real> acc[D];
    for (int d = 0; d < D; ++d) acc[d] = {f.a[d], a_prev[d]};
    const cpu::Split<Real> mu{f.dtc, mu_prev};
    // Per share, then combined: a minimum and an integer count, the same in any order.
    std::vector<double> dt_share(size_t(threads_), 1e300);
    std::vector<int> bad_share(size_t(threads_), 0);
    const auto k = k_;
    const int32_t* const ws = wall_start();
    // The sums, then gravity and the bounds after a barrier, in one parallel region.
    auto sums = [&](int t) {
      cpu::for_share_layers<D>(g_, fstart_.data(), ws, part_, t, [&](int i, const auto& rows) {
        cpu::force_half<P, D>(i, rows, f, pr, c, acc, mu, b, g_, k_);
      });
    };
    auto finish = [&](int t) {
      double dt_min = 1e300;
      int bad = 0;
      for (int i = part_.first(t); i < part_.first(t + 1); ++i) {
        Vec<D, Real> sum;
        for (int d = 0; d < D; ++d) sum[d] = f.a[d][i] + a_prev[d][i];
        const auto r = finish_force<Real, D>(k, sum, c[i], gmax(f.dtc[i], mu_prev[i]));
        bool ok = std::isfinite(double(r.dt)) && std::isfinite(double(f.rho[i]));
        for (int d = 0; d < D; ++d) {
          f.a[d][i] = r.a[d];
          ok = ok && std::isfinite(double(r.a[d]));
        }
        f.dtc[i] = r.dt;
        if (f.ghost[i]) continue;  // its owner counts it
        dt_min = std::min(dt_min, double(r.dt));
        bad += ok ? 0 : 1;
      }
      dt_share[size_t(t)] = dt_min;
      bad_share[size_t(t)] = bad;
    };
    cpu::for_each_share(part_, sums, finish);
    ForceSummary out{1e300, 0};
    for (int t = 0; t < threads_; ++t) {
      out.dt_min = std::min(out.dt_min, dt_share[size_t(t)]);
      out.non_finite += bad_share[size_t(t)];
    }
    return out;
  }

  void integrate(double dt) override {
    if (!paper_) return scheme_integrate(dt);
    const auto f = hp_.fluid_view();
    const GridFrame<D> g = g_;
    for_each_particle([&](int i) {
      if (!f.ghost[i]) kick_drift<P, D>(i, f, dt, g);  // ghosts are dropped before the next step
    });
  }

  // ---- the configurable scheme ([scheme], core/physics/scheme_terms.hpp) ---------------------
  bool continuity() const { return phys_.density == DensityKind::continuity; }
  bool verlet() const { return !paper_ && phys_.integrator == IntegratorKind::verlet; }
  bool antuono() const { return continuity() && phys_.diffusion == DiffusionKind::antuono; }
  bool shifting() const { return !paper_ && phys_.shifting != ShiftingKind::none; }
  bool dynamic_walls() const { return phys_.walls != WallKind::repulsive; }  // walls with a density to integrate (dbc, mdbc)
  bool leapfrog_continuity() const {
    return !paper_ && phys_.integrator == IntegratorKind::leapfrog && continuity();
  }

  // Leapfrog's last drho/dt, Verlet's previous-step velocity and density and its step count, in
  // the checkpoint.
  void save_extra(std::ostream& out, const typename Base::ExtraRows& rows) const override {
    if (leapfrog_continuity()) this->put_array(out, rho_n_.data(), rho_n_.size(), rows);  // the last drho/dt
    if (!verlet()) return;
    for (int d = 0; d < D; ++d) this->put_array(out, v_n_[d].data(), v_n_[d].size(), rows);
    this->put_array(out, rho_n_.data(), rho_n_.size(), rows);
    const uint64_t count = verlet_count_;
    this->put_array(out, &count, 1, typename Base::ExtraRows{});
  }
  void load_extra(std::istream& in, const typename Base::ExtraRows& rows) override {
    walls_ready_ = true;  // a dynamic wall's density came with the boundary fields
    if (leapfrog_continuity()) this->get_array(in, rho_n_, rows, "leapfrog drho");
    if (!verlet()) return;
    for (int d = 0; d < D; ++d) this->get_array(in, v_n_[d], rows, "verlet v_old");
    this->get_array(in, rho_n_, rows, "verlet rho_old");
    verlet_count_ = this->get_count(in, "verlet step");
  }

  // The state beyond the field list that a particle takes along wherever it goes (the sort, a
  // compaction, a move to another process): leapfrog's last drho/dt, Verlet's previous-step
  // values, and in the middle of a symplectic step its start values. fn(vector) for each.
  template <class Fn>
  void for_each_carried(Fn&& fn) {
    const bool start = mid_step_ || verlet();
    if (start) {
      for (int d = 0; d < D; ++d) fn(v_n_[d]);
    }
    if (start || leapfrog_continuity()) fn(rho_n_);
  }

  // The density of the step's positions (summation with the scheme's kernel; a continuity
  // density is already there), the EOS, and leapfrog's first half kick; the accumulators of the
  // pair sweep zeroed.
  void scheme_density(double dt_prev) {
    const auto f = hp_.fluid_view();
    const auto b = hp_.boundary_view();
    const int n = f.n;
    for (auto* v : {&pr_, &c_, &inv_rho_, &mu_prev_, &drho_, &drho_prev_}) v->resize(size_t(n));
    for (int d = 0; d < D; ++d) a_prev_[d].resize(size_t(n));
    const double half_dt = phys_.integrator == IntegratorKind::leapfrog && dt_prev > 0 ? 0.5 * dt_prev : 0.0;
    const int32_t* const ws = wall_start();
    with_kernel<D, Real>(phys_.kernel, phys_.h, [&](auto kern) {
      const Real w0 = kern.w(Real(0));
      const cpu::Split<Real> rho_sum{f.rho, rho_prev_.data()};
      auto sums = [&](int t) {
        if (continuity()) return;
        cpu::for_share_layers<D>(g_, fstart_.data(), ws, part_, t, [&](int i, const auto& rows) {
          cpu::density_half_with<P, D>(i, rows, f, rho_sum, b, g_, kern);
        });
      };
      auto finish = [&](int t) {
        for (int i = part_.first(t); i < part_.first(t + 1); ++i) {
          // leapfrog with a continuity density: rho is kicked as v is, with the last drho/dt
          const Real rho = !continuity() ? st_.mass * (w0 + (f.rho[i] + rho_prev_[size_t(i)]))
                           : half_dt > 0 && leapfrog_continuity() ? f.rho[i] + Real(half_dt) * rho_n_[size_t(i)]
                                                                 : f.rho[i];
          const Real p = st_.eos.pressure(rho);
          f.rho[i] = rho;
          f.p[i] = p;
          pr_[size_t(i)] = pressure_term(rho, p);
          c_[size_t(i)] = st_.eos.sound_speed(rho);
          inv_rho_[size_t(i)] = Real(1) / rho;
          if (half_dt > 0 && !f.ghost[i]) kick<P, D>(i, f, half_dt);  // a ghost's velocity comes from its owner
          for (int d = 0; d < D; ++d) f.a[d][i] = a_prev_[d][size_t(i)] = Real(0);
          f.dtc[i] = mu_prev_[size_t(i)] = drho_[size_t(i)] = drho_prev_[size_t(i)] = Real(0);
        }
      };
      cpu::for_each_share(part_, sums, finish);
    });
  }

  // The wall particles' p / rho^2 and sound speed for the sweep, as scheme_wall_neighbour
  // computes them per pair (the same bits): dynamic walls' from their density and pressure of
  // this step; zeros for repulsive walls, whose pairs do not read them.
  void wall_terms(const BoundaryView<P, D>& b) {
    const size_t n = size_t(b.n);
    if (!dynamic_walls()) {  // zeros, written when the walls' count changes (a regrid), not every step
      if (wall_pr_.size() != n) {
        wall_pr_.assign(n, Real(0));
        wall_c_.assign(n, Real(0));
      }
      return;
    }
    wall_pr_.resize(n);
    wall_c_.resize(n);
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int j = 0; j < b.n; ++j) {
      wall_pr_[size_t(j)] = pressure_term(b.rho[j], b.p[j]);
      wall_c_[size_t(j)] = st_.eos.sound_speed(b.rho[j]);
    }
  }

  // One pair sweep (scheme_half.hpp) into a, drho/dt and max |mu|, then gravity and the
  // time-step bound per particle.
  ForceSummary scheme_forces() {
    const auto f = hp_.fluid_view();
    const auto b = hp_.boundary_view();
    cpu::SchemeSums<Real, D> sums_out;
    for (int d = 0; d < D; ++d) sums_out.acc[d] = {f.a[d], a_prev_[d].data()};
    sums_out.drho = {drho_.data(), drho_prev_.data()};
    sums_out.mu = {f.dtc, mu_prev_.data()};
    std::vector<double> dt_share(size_t(threads_), 1e300);
    std::vector<int> bad_share(size_t(threads_), 0);
    const int32_t* const ws = wall_start();
    GradientArrays<Real, D> G;
    if (antuono()) {
      gradient_pass();
      for (int d = 0; d < D; ++d) G.d[d] = grad_[d].data();
    }
    if (dynamic_walls()) wall_pass();
    wall_terms(b);
    with_kernel<D, Real>(phys_.kernel, phys_.h, [&](auto kern) {
      auto sums = [&](int t) {
        cpu::for_share_layers<D>(g_, fstart_.data(), ws, part_, t, [&](int i, const auto& rows) {
          cpu::scheme_half<P, decltype(kern), D>(i, rows, f, pr_.data(), c_.data(), inv_rho_.data(), sums_out, b,
                                                 g_, kern, st_, G, wall_pr_.data(), wall_c_.data());
        });
      };
      auto finish = [&](int t) {
        double dt_min = 1e300;
        int bad = 0;
        for (int i = part_.first(t); i < part_.first(t + 1); ++i) {
          Vec<D, Real> acc;
          for (int d = 0; d < D; ++d) acc[d] = f.a[d][i] + a_prev_[d][size_t(i)];
          const Real bound = scheme_finish<Real, D>(st_, acc, c_[size_t(i)], gmax(f.dtc[i], mu_prev_[size_t(i)]));
          drho_[size_t(i)] += drho_prev_[size_t(i)];
          bool ok = std::isfinite(double(bound)) && std::isfinite(double(f.rho[i])) &&
                    std::isfinite(double(drho_[size_t(i)]));
          for (int d = 0; d < D; ++d) {
            f.a[d][i] = acc[d];
            ok = ok && std::isfinite(double(acc[d]));
          }
          f.dtc[i] = bound;
          if (f.ghost[i]) continue;  // its owner counts it
          dt_min = std::min(dt_min, double(bound));
          bad += ok ? 0 : 1;
        }
        dt_share[size_t(t)] = dt_min;
        bad_share[size_t(t)] = bad;
      };
      cpu::for_each_share(part_, sums, finish);
    });
    ForceSummary out{1e300, 0};
    for (int t = 0; t < threads_; ++t) {
      out.dt_min = std::min(out.dt_min, dt_share[size_t(t)]);
      out.non_finite += bad_share[size_t(t)];
    }
    // The shift's sums at the positions of the step's last force evaluation (symplectic: the
    // corrector's, at the half step).
    if (shifting() && (phys_.integrator != IntegratorKind::symplectic || mid_step_)) shift_pass();
    return out;
  }

  // Particle shifting's grad C of every fluid particle (core/physics/shifting.hpp): one symmetric
  // sweep into grad C and div r, then the free surface's particles zeroed.
  void shift_pass() {
    const auto f = hp_.fluid_view();
    const auto b = hp_.boundary_view();
    const size_t n = size_t(f.n);
    cpu::ShiftSums<Real, D> sums;
    for (int e = 0; e < D + 1 + D * D; ++e) {
      shift_sum_[e].assign(n, Real(0));
      shift_prev_[e].assign(n, Real(0));
    }
    for (int d = 0; d < D; ++d) sums.g[d] = {shift_sum_[d].data(), shift_prev_[d].data()};
    sums.div = {shift_sum_[D].data(), shift_prev_[D].data()};
    for (int e = 0; e < D * D; ++e) sums.gv[e] = {shift_sum_[D + 1 + e].data(), shift_prev_[D + 1 + e].data()};
    for (auto& a : shift_g_) a.resize(n);
    const auto terms = ShiftTerms<Real, D>::make(phys_);
    const int32_t* const ws = wall_start();
    with_kernel<D, Real>(phys_.kernel, phys_.h, [&](auto kern) {
      auto sweep = [&](int t) {
        cpu::for_share_layers<D>(g_, fstart_.data(), ws, part_, t, [&](int i, const auto& rows) {
          cpu::shift_half<P, decltype(kern), D>(i, rows, f, inv_rho_.data(), sums, b, g_, kern, terms);
        });
      };
      auto finish = [&](int t) {
        for (int i = part_.first(t); i < part_.first(t + 1); ++i) {
          Real gv[D];
          for (int d = 0; d < D; ++d) gv[d] = shift_sum_[d][size_t(i)] + shift_prev_[d][size_t(i)];
          const auto gi = surface_masked<Real, D>(terms, gv, shift_sum_[D][size_t(i)] + shift_prev_[D][size_t(i)]);
          for (int d = 0; d < D; ++d) shift_g_[d][size_t(i)] = gi[d];
          for (int e = 0; e < D * D; ++e)
            shift_g_[D + e][size_t(i)] = shift_sum_[D + 1 + e][size_t(i)] + shift_prev_[D + 1 + e][size_t(i)];
        }
      };
      cpu::for_each_share(part_, sweep, finish);
    });
    shift_fresh_ = true;
  }

  // The shift after the step's drift (every integrator's last position update).
  void shift_positions(double dt) {
    if (!shifting()) return;
    if (!shift_fresh_) throw std::logic_error("particle shifting: no concentration gradient of this step's order");
    const auto f = hp_.fluid_view();
    const GridFrame<D> g = g_;
    ShiftArrays<Real, D> sa;
    for (int d = 0; d < D; ++d) sa.d[d] = shift_g_[d].data();
    for (int e = 0; e < D * D; ++e) sa.gv[e] = shift_g_[D + e].data();
    const double coef_h = ShiftTerms<Real, D>::make(phys_).coef_h;
    for_each_particle([&](int i) {
      if (!f.ghost[i]) apply_shift<P, D>(i, f, sa, coef_h, dt, g);
    });
  }

  // Dynamic walls (core/physics/dynamic_walls.hpp), each wall particle a gather of its own (any
  // thread count: the same bits). dbc: on a run's first evaluation their density from the
  // hydrostatic fluid around them, then every evaluation their pressure (what the pair sweep
  // reads) and drho/dt. mdbc: every evaluation their density and velocity from the ghost node,
  // and the pressure.
  void wall_pass() {
    const auto f = hp_.fluid_view();
    const auto w = hp_.boundary_view();
    const CellTable fc{fstart_.data()};
    wall_drho_.resize(size_t(w.n));
    Real* const wd = wall_drho_.data();
    const auto k = st_;
    const GridFrame<D> g = g_;
    const bool first = !walls_ready_;
    const bool mdbc = phys_.walls == WallKind::mdbc, no_slip = phys_.wall_slip == WallSlip::no_slip;
    with_kernel<D, Real>(phys_.kernel, phys_.h, [&](auto kern) {
#pragma omp parallel for schedule(static) num_threads(threads_)
      for (int b = 0; b < w.n; ++b) {
        if (first) w.rho[b] = wall_initial_density_of<P, D>(b, w, f, fc, g, kern, k);
        if (mdbc) {
          const auto s = mdbc_state_of<P, D>(b, w, f, fc, g, kern, k, no_slip);
          w.rho[b] = s.rho;  // rho0 and at rest when not submerged
          for (int d = 0; d < D; ++d) w.v[d][b] = s.v[d];
        }
        w.p[b] = k.eos.pressure(w.rho[b]);
        wd[b] = mdbc ? Real(0) : wall_continuity_of<P, D>(b, w, f, fc, g, kern, k);
      }
    });
    const auto& img = this->wall_images_;
    for (size_t k2 = 0; k2 < img.size(); k2 += 2) copy_wall_state<P, D>(w, wd, img[k2], img[k2 + 1]);
    // A wall next to a neighbour's cells: its owner's state (computed from the fluid there).
    if (this->exchange_) this->exchange_->refresh_walls(*this);
    walls_ready_ = true;
  }
  // The walls' density over a step of dt from rho_start at the rate of the last evaluation.
  void advance_walls(const Real* rho_start, double dt) {
    const auto w = hp_.boundary_view();
    const Real* const wd = wall_drho_.data();
    const Real rho0 = st_.eos.rho0, h = Real(dt);
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int b = 0; b < w.n; ++b) w.rho[b] = advance_wall_density(rho_start[b], wd[b], h, rho0);
  }

  // Antuono's renormalised density gradient G of every particle (core/physics/density_gradient.hpp):
  // one symmetric sweep into M and g, then G = M^-1 g per particle. A decomposed run's ghosts get
  // their owners' G (the exchange's refresh of derived values) before the force sweep reads it.
  void gradient_pass() {
    constexpr int NM = kSymmetricEntries<D>;
    const auto f = hp_.fluid_view();
    const size_t n = size_t(f.n);
    cpu::GradientSums<Real, D> sums;
    for (int e = 0; e < NM + D; ++e) {
      gsum_[e].assign(n, Real(0));
      gsum_prev_[e].assign(n, Real(0));
    }
    for (int e = 0; e < NM; ++e) sums.m[e] = {gsum_[e].data(), gsum_prev_[e].data()};
    for (int d = 0; d < D; ++d) sums.g[d] = {gsum_[NM + d].data(), gsum_prev_[NM + d].data()};
    for (int d = 0; d < D; ++d) grad_[d].resize(n);
    const int32_t* const ws = wall_start();
    with_kernel<D, Real>(phys_.kernel, phys_.h, [&](auto kern) {
      auto sweep = [&](int t) {
        cpu::for_share_layers<D>(g_, fstart_.data(), ws, part_, t, [&](int i, const auto& rows) {
          cpu::gradient_half<P, decltype(kern), D>(i, rows, f, inv_rho_.data(), sums, g_, kern, st_.mass);
        });
      };
      auto finish = [&](int t) {
        for (int i = part_.first(t); i < part_.first(t + 1); ++i) {
          Real m[NM], gv[D];
          for (int e = 0; e < NM; ++e) m[e] = gsum_[e][size_t(i)] + gsum_prev_[e][size_t(i)];
          for (int d = 0; d < D; ++d) gv[d] = gsum_[NM + d][size_t(i)] + gsum_prev_[NM + d][size_t(i)];
          const auto Gi = renormalised_gradient<Real, D>(m, gv);
          for (int d = 0; d < D; ++d) grad_[d][size_t(i)] = Gi[d];
        }
      };
      cpu::for_each_share(part_, sweep, finish);
    });
    if (this->exchange_) this->exchange_->refresh_derived(*this);
  }

  // Leapfrog: the second half kick, the drift and (continuity) the density's second half kick. Symplectic:
  // the predictor, a neighbour search and pair sweep at the half step, the corrector
  // (core/integrate.hpp). The search is redone because the cell table must hold every pair
  // within the support at the half-step positions (DualSPHysics keeps the step's cells instead).
  void scheme_integrate(double dt) {
    const GridFrame<D> g = g_;
    const Real* const drho = continuity() ? drho_.data() : nullptr;
    if (phys_.integrator == IntegratorKind::leapfrog) {
      const auto f = hp_.fluid_view();
      // A continuity density is kicked as the velocity is: rho^(n+1/2) = rho^n + dt/2 drho^n here,
      // and the next step's density pass completes it with the same drho^n (kept in rho_n_).
      Real* const last = rho_n_.data();
      for_each_particle([&](int i) {
        if (f.ghost[i]) return;  // dropped before the next step
        kick_drift<P, D>(i, f, dt, g);
        if (drho) {
          f.rho[i] = f.rho[i] + Real(0.5 * dt) * drho[i];
          last[i] = drho[i];
        }
      });
      shift_positions(dt);
      if (dynamic_walls()) advance_walls(hp_.boundary_view().rho, dt);  // forward Euler
      return;
    }
    if (verlet()) {
      const auto f = hp_.fluid_view();
      Vel* vo[D];
      for (int d = 0; d < D; ++d) vo[d] = v_n_[d].data();
      Real* const ro = rho_n_.data();
      const bool euler = verlet_count_ % uint64_t(std::max(phys_.verlet_every, 1)) == 0;
      for_each_particle([&](int i) {
        if (!f.ghost[i]) verlet_step<P, D>(i, f, vo, ro, drho, dt, euler, g);  // ghosts: dropped next step
      });
      shift_positions(dt);
      if (dynamic_walls()) advance_walls(hp_.boundary_view().rho, dt);  // forward Euler
      ++verlet_count_;
      return;
    }
    {
      const auto f = hp_.fluid_view();
      rho_n_.resize(size_t(f.n));
      for (int d = 0; d < D; ++d) v_n_[d].resize(size_t(f.n));
      Vel* vn[D];
      for (int d = 0; d < D; ++d) vn[d] = v_n_[d].data();
      Real* const rn = rho_n_.data();
      for_each_particle([&](int i) {
        if (!f.ghost[i]) symplectic_predict<P, D>(i, f, vn, rn, drho, dt, g);  // ghosts: remade of the predicted
      });
      if (dynamic_walls()) {  // the walls' midpoint rule: to the half step at the start's rate, then the step at the half's
        const auto w = hp_.boundary_view();
        wall_rho_n_.assign(w.rho, w.rho + w.n);
        advance_walls(wall_rho_n_.data(), 0.5 * dt);
      }
    }
    this->clock_->mark(Phase::integrate);
    mid_step_ = true;  // the start values move with their particles (sort, migration)
    this->evaluate(0.0);
    mid_step_ = false;
    const auto f = hp_.fluid_view();
    Vel* vn[D];
    for (int d = 0; d < D; ++d) vn[d] = v_n_[d].data();
    const Real* const rn = rho_n_.data();
    const Real* const dr = continuity() ? drho_.data() : nullptr;
    for_each_particle([&](int i) {
      if (!f.ghost[i]) symplectic_correct<P, D>(i, f, vn, rn, dr, dt, g);
    });
    shift_positions(dt);
    if (dynamic_walls()) advance_walls(wall_rho_n_.data(), dt);
  }

  // body(i) for every fluid particle, each thread over its share (the same particles in every
  // loop of a step: thread_partition.hpp).
  template <class Body>
  void for_each_particle(Body&& body) const {
    cpu::for_each_share(part_, [&](int t) {
      for (int i = part_.first(t); i < part_.first(t + 1); ++i) body(i);
    });
  }

  // ---- HaloStore: a decomposed run's exchange, on the live host arrays ------------------------
  int32_t cell_on_axis(const FluidView<P, D>& f, int i, int axis) const {
    return P::cell_of(P::template load<D>(f.x, f.cell, i), g_)[axis];
  }
  void drop_ghosts_and_lost() override {
    const auto f = hp_.fluid_view();
    std::vector<int32_t> keep, lost;
    keep.reserve(size_t(f.n));
    for (int i = 0; i < f.n; ++i) {
      if (f.ghost[i]) continue;
      (bin_of<P, D>(f, i, g_, this->rho_min_, this->rho_max_, ncells_) == ncells_ ? lost : keep).push_back(i);
    }
    if (!lost.empty()) this->record_lost(lost.data(), lost.size());
    if (keep.size() != size_t(f.n)) {
      compact_host(hp_.f, keep);
      for_each_carried([&](auto& v) { keep_rows(v, keep); });
    }
    this->ghosts_ = 0;
  }
  void take_outside(int axis, int lo, int hi, PackedParticles& below, PackedParticles& above) override {
    const auto f = hp_.fluid_view();
    std::vector<int32_t> keep, lower, upper;
    keep.reserve(size_t(f.n));
    for (int i = 0; i < f.n; ++i) {
      const int32_t c = cell_on_axis(f, i, axis);
      (c < lo ? lower : c > hi ? upper : keep).push_back(i);
    }
    pack_host(hp_.f, lower.data(), lower.size(), kSaved, below);
    pack_host(hp_.f, upper.data(), upper.size(), kSaved, above);
    for_each_carried([&](auto& v) {  // after the fields: what else the particle carries
      append_rows(v, lower.data(), lower.size(), below.bytes);
      append_rows(v, upper.data(), upper.size(), above.bytes);
    });
    if (keep.size() != size_t(f.n)) {
      compact_host(hp_.f, keep);
      for_each_carried([&](auto& v) { keep_rows(v, keep); });
    }
  }
  void append(const PackedParticles& in, bool ghost, ParticleSelection* slots) override {
    const size_t n0 = hp_.nf();
    resize_fields(hp_.f, n0 + in.count);
    std::vector<int32_t> idx(in.count);
    const auto f = hp_.fluid_view();
    for (size_t k = 0; k < in.count; ++k) {
      idx[k] = int32_t(n0 + k);
      f.rho[n0 + k] = Real(this->rho0_);  // what the message does not carry: recomputed this step
    }
    size_t at = unpack_host(hp_.f, idx.data(), in);
    for_each_carried([&](auto& v) {  // a ghost's rows stay unused (it is dropped at the next exchange)
      v.resize(n0 + in.count);
      if (!ghost) at = read_rows(v, n0, in.count, in.bytes, at);
    });
    if (at != in.bytes.size())
      throw std::runtime_error("halo exchange: a message holds more than this scheme's particles carry");
    for (size_t k = 0; k < in.count; ++k) f.ghost[n0 + k] = ghost ? 1 : 0;
    if (ghost) this->ghosts_ += in.count;
    if (slots) slots->index = std::move(idx);
  }
  void pack_layer(int axis, int layer, unsigned flags, PackedParticles& out, ParticleSelection& sel) override {
    const auto f = hp_.fluid_view();
    sel.index.clear();
    for (int i = 0; i < f.n; ++i)
      if (cell_on_axis(f, i, axis) == layer) sel.index.push_back(i);
    pack_host(hp_.f, sel.index.data(), sel.index.size(), flags, out);
  }
  void pack(const ParticleSelection& sel, unsigned flags, PackedParticles& out) override {
    pack_host(hp_.f, sel.index.data(), sel.index.size(), flags, out);
  }
  void unpack(const ParticleSelection& sel, const PackedParticles& in) override {
    unpack_host(hp_.f, sel.index.data(), in);
  }
  void remap(ParticleSelection& sel) const override {
    for (int32_t& i : sel.index) i = inv_perm_[size_t(i)];
  }
  // The force pass reads p / rho^2 and the sound speed of a neighbour: a ghost's follow from the
  // density and pressure its owner computed (received), by products and a quotient that leave
  // the compiler nothing to contract, so they are the owner's bits.
  void ghosts_refreshed() override {
    const auto f = hp_.fluid_view();
    for (int i = 0; i < f.n; ++i) {
      if (!f.ghost[i]) continue;
      pr_[size_t(i)] = pressure_term(f.rho[i], f.p[i]);
      c_[size_t(i)] = k_.eos.sound_speed(f.rho[i]);
      if (!paper_) inv_rho_[size_t(i)] = Real(1) / f.rho[i];  // as scheme_density computes it
    }
  }

  void pack_derived(const ParticleSelection& sel, PackedParticles& out) override {
    HaloStore::pack_derived(sel, out);  // the empty message of sel.index.size() particles
    if (!antuono()) return;
    for (int d = 0; d < D; ++d) append_rows(grad_[d], sel.index.data(), sel.index.size(), out.bytes);
  }
  void unpack_derived(const ParticleSelection& sel, const PackedParticles& in) override {
    if (!antuono()) return;
    size_t at = 0;
    for (int d = 0; d < D; ++d) at = read_rows_at(grad_[d], sel.index.data(), sel.index.size(), in.bytes, at);
  }

  // Dynamic walls next to a cut (HaloStore::pack_walls): their state as this process computed it
  // (the owner's, for the neighbour's copies), in doubles (every Real and Vel round-trips).
  void pack_walls(const ParticleSelection& sel, PackedParticles& out) const override {
    const auto w = hp_.boundary_view();
    const size_t n = sel.index.size();
    std::vector<double> v(n * this->kWallValues);
    for (size_t k = 0; k < n; ++k) {
      const int32_t b = sel.index[k];
      v[k] = double(w.rho[b]);
      v[n + k] = double(w.p[b]);
      v[2 * n + k] = double(wall_drho_[size_t(b)]);
      for (int d = 0; d < D; ++d) v[(3 + size_t(d)) * n + k] = double(w.v[d][b]);
    }
    this->wall_message(sel, v, out);
  }
  void unpack_walls(const ParticleSelection& sel, const PackedParticles& in) override {
    const auto w = hp_.boundary_view();
    const std::vector<double> v = this->wall_message_values(sel, in);
    const size_t n = sel.index.size();
    for (size_t k = 0; k < n; ++k) {
      const int32_t b = sel.index[k];
      w.rho[b] = Real(v[k]);
      w.p[b] = Real(v[n + k]);
      wall_drho_[size_t(b)] = Real(v[2 * n + k]);
      for (int d = 0; d < D; ++d) w.v[d][b] = Vel(v[(3 + size_t(d)) * n + k]);
    }
  }

  void regridded() override {}  // the cell tables follow ncells_ at the next sort

  void pull(unsigned) const override {}  // hp_ is the live storage
  void push() override {}

  double scratch_bytes() const override {
    // The shadow arrays of the reorder, the sort's permutation and start table, the per-step
    // p / rho^2 and sound speed, and the from-previous-layer accumulators (rho, mu, a).
    const double per_fluid = HostParticles<P, D>::Fluid::bytes_per_particle(kPermuted) + 4 + (2 + 2 + D) * sizeof(Real);
    return per_fluid * double(hp_.nf());
  }

  const int32_t* wall_start() const { return hp_.nb() > 0 ? bstart_.data() : nullptr; }

  int threads_ = 1;
  cpu::ThreadPartition part_;  // the threads' shares of this step
  CellSorter sorter_;
  std::vector<int32_t> fstart_, perm_, inv_perm_;
  typename HostParticles<P, D>::Fluid shadow_;  // the reorder gathers into it, then it swaps
  std::vector<Real> pr_, c_;  // p / rho^2 and sound speed of each fluid particle, this step
  // The from-previous-layer accumulators of the symmetric sums (half_stencil.hpp); the own-layer
  // ones are rho, a and dtc themselves.
  std::vector<Real> rho_prev_, mu_prev_, a_prev_[D];
  // The configurable scheme (all unused by the paper's).
  bool paper_;
  PhysicsParams phys_;
  SchemeTerms<Real, D> st_;
  std::vector<Real> drho_, drho_prev_;  // drho/dt (own layer; from the previous layer)
  std::vector<Real> grad_[D];           // Antuono's renormalised density gradient, per axis
  std::vector<Real> gsum_[kSymmetricEntries<D> + D], gsum_prev_[kSymmetricEntries<D> + D];  // its M, g
  std::vector<Real> inv_rho_;           // 1 / rho of each fluid particle, this step
  std::vector<Real> shift_g_[D + D * D];  // shifting: grad C per axis (0 at the free surface), grad v, this step
  std::vector<Real> shift_sum_[D + 1 + D * D], shift_prev_[D + 1 + D * D];  // their sums: grad C, div r, grad v
  bool shift_fresh_ = false;            // shift_g_ is of the particles' present order
  std::vector<Real> wall_pr_, wall_c_;  // p / rho^2 and sound speed of each wall particle, this step
  std::vector<Real> wall_drho_;         // dynamic walls: drho/dt of each wall particle
  std::vector<Real> wall_rho_n_;        // dynamic walls: the density at a symplectic step's start
  bool walls_ready_ = false;            // dynamic walls: their first density has been set
  bool mid_step_ = false;               // between a symplectic predictor and corrector
  uint64_t verlet_count_ = 0;           // Verlet steps done (an Euler step every verlet_every)
  // A symplectic step's start density and velocity, or Verlet's previous-step ones (and their
  // reorder copies).
  std::vector<Real> rho_n_, rho_n_tmp_;
  std::vector<Vel> v_n_[D], v_n_tmp_[D];
};

template <class P>
std::unique_ptr<Solver> make_for_dim(const SolverSetup& s) {
  switch (s.dim) {
    case 1: return std::make_unique<CpuSolver<P, 1>>(s);
    case 2: return std::make_unique<CpuSolver<P, 2>>(s);
    case 3: return std::make_unique<CpuSolver<P, 3>>(s);
  }
  throw std::invalid_argument(fmt::format("dimension {} is not 1, 2 or 3", s.dim));
}

}  // namespace

std::unique_ptr<Solver> make_cpu_solver(const SolverSetup& s, const std::string& precision) {
#define GRIDSPH_CPU_CASE(P) \
  if (precision == P::name) return make_for_dim<P>(s);
  GRIDSPH_FOR_EACH_POLICY(GRIDSPH_CPU_CASE)
#undef GRIDSPH_CPU_CASE
  throw std::invalid_argument(fmt::format("unknown precision '{}' (expected {})", precision, precision_names_text()));
}

}  // namespace gridsph
