#include "cpu/cpu_solver.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <istream>
#include <ostream>

#include "core/constants.hpp"
#include "core/integrate.hpp"
#include "core/interaction.hpp"
#include "cpu/cell_sort.hpp"
#include "cpu/half_stencil.hpp"
#include "sim/host_particles.hpp"

namespace gridsph {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

template <class P, int D>
class CpuSolver final : public Solver {
  using Real = typename P::Real;
  using Vel = typename P::Vel;
  using Coord = typename P::Coord;

 public:
  explicit CpuSolver(const SolverSetup& s)
      : g_(make_frame<D>(s)), k_(Constants<Real, D>::make(s.physics)), rho0_(s.physics.rho0) {
    threads_ = s.threads > 0 ? s.threads : omp_get_max_threads();
    hp_.init(s, g_);
    ncells_ = int(g_.cell_count());
    hp_.sort_boundary(g_, bstart_);  // boundary particles never move: sorted once
  }

  std::string backend() const override { return "cpu"; }
  std::string precision() const override { return P::name; }
  int dim() const override { return D; }
  size_t n_fluid() const override { return hp_.nf(); }
  size_t n_boundary() const override { return hp_.nb(); }

  double begin_step(double dt_prev) override {
    auto t0 = Clock::now();
    sort_fluid();
    times_.search += seconds_since(t0);

    // Density: the symmetric sums (half_stencil.hpp) into rho and rho_prev_, then per particle
    // the mass and self term, the EOS, p / rho^2, the sound speed and the first half kick (the
    // kick touches only v_i, which the density pass does not read). The force accumulators are
    // zeroed there for the force sums that follow.
    t0 = Clock::now();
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
    const int32_t* const wall_start = b.n > 0 ? bstart_.data() : nullptr;
    cpu::for_each_layer<D>(g_, fstart_.data(), wall_start, threads_, [&](int i, const auto& rows) {
      cpu::density_half<P, D>(i, rows, f, rho_sum, b, g_, k_);
    });
    const double half_dt = dt_prev > 0 ? 0.5 * dt_prev : 0.0;
    const Real w0 = k_.kernel.w(Real(0));
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int i = 0; i < n; ++i) {
      const Real rho = k_.mass * (w0 + (f.rho[i] + rho_prev[i]));
      const Real p = k_.eos.pressure(rho);
      f.rho[i] = rho;
      f.p[i] = p;
      pr[i] = pressure_term(rho, p);
      c[i] = k_.eos.sound_speed(rho);
      if (half_dt > 0) kick<P, D>(i, f, half_dt);
      for (int d = 0; d < D; ++d) f.a[d][i] = a_prev[d][i] = Real(0);
      f.dtc[i] = mu_prev[i] = Real(0);
    }
    times_.density += seconds_since(t0);

    // Forces: the symmetric sums into a + a_prev_ (acceleration) and dtc + mu_prev_ (largest
    // |mu_ij|), then gravity and the time-step bound per particle.
    t0 = Clock::now();
    cpu::Split<Real> acc[D];
    for (int d = 0; d < D; ++d) acc[d] = {f.a[d], a_prev[d]};
    const cpu::Split<Real> mu{f.dtc, mu_prev};
    cpu::for_each_layer<D>(g_, fstart_.data(), wall_start, threads_, [&](int i, const auto& rows) {
      cpu::force_half<P, D>(i, rows, f, pr, c, acc, mu, b, g_, k_);
    });
    double dt_min = 1e300;
    int bad = 0;
#pragma omp parallel for schedule(static) num_threads(threads_) reduction(min : dt_min) reduction(+ : bad)
    for (int i = 0; i < n; ++i) {
      Vec<D, Real> sum;
      for (int d = 0; d < D; ++d) sum[d] = f.a[d][i] + a_prev[d][i];
      const auto r = finish_force<Real, D>(k_, sum, c[i], gmax(f.dtc[i], mu_prev[i]));
      bool ok = std::isfinite(double(r.dt)) && std::isfinite(double(f.rho[i]));
      for (int d = 0; d < D; ++d) {
        f.a[d][i] = r.a[d];
        ok = ok && std::isfinite(double(r.a[d]));
      }
      f.dtc[i] = r.dt;
      dt_min = std::min(dt_min, double(r.dt));
      bad += ok ? 0 : 1;
    }
    times_.forces += seconds_since(t0);
    if (bad) report_non_finite();
    return double(k_.courant) * dt_min;
  }

  void end_step(double dt) override {
    const auto t0 = Clock::now();
    const auto f = hp_.fluid_view();
    const int n = f.n;
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int i = 0; i < n; ++i) kick_drift<P, D>(i, f, dt, g_);
    times_.integrate += seconds_since(t0);
  }

  void snapshot(Snapshot& out) const override {
    const_cast<HostParticles<P, D>&>(hp_).fill_snapshot(out, g_, rho0_);
  }

  void save_state(std::ostream& o) const override { hp_.save(o); }
  void load_state(std::istream& in) override { hp_.load(in); }

  PhaseTimes times() const override { return times_; }
  void reset_times() override { times_ = PhaseTimes{}; }
  double bytes_per_particle() const override {
    // Storage plus the shadow arrays of the reorder, the sort's permutation, the per-step
    // p / rho^2 and sound speed, and the from-previous-layer accumulators (rho, mu, a).
    const double shadow = D * (sizeof(Coord) + (P::cell_relative ? 4 : 0) + sizeof(Vel) + sizeof(Real)) + 4 + 4;
    const double scratch = (shadow + 4 + (2 + 2 + D) * sizeof(Real)) * double(hp_.nf()) /
                           double(hp_.nf() + hp_.nb());
    return hp_.bytes_per_particle(size_t(ncells_)) + scratch;
  }

 private:
  // Bins the fluid particles (the key pass of the sort: a particle outside the domain stops the
  // run) and reorders every moving array by cell in one gather pass into the shadow arrays, which
  // then swap places with the live ones: three parallel passes per step, whatever the field count.
  void sort_fluid() {
    auto f = hp_.fluid_view();
    const GridFrame<D> g = g_;
    const int outside = sorter_.sort_keyed(
        [f, g](int i) {
          const auto c = P::cell_of(P::template load<D>(f.x, f.cell, i), g);
          return g.inside(c) ? g.linear(c) : int32_t(-1);
        },
        f.lin, f.n, ncells_, threads_, fstart_, perm_);
    if (outside >= 0) {
      const auto xd = P::to_double(P::template load<D>(f.x, f.cell, outside), g_);
      throw SolverError(fmt::format("fluid particle {} left the domain at ({})", hp_.id[outside],
                                    format_position<D>(xd)));
    }
    const int n = f.n;
    for (int d = 0; d < D; ++d) {
      sx_[d].resize(size_t(n));
      if (P::cell_relative) scell_[d].resize(size_t(n));
      sv_[d].resize(size_t(n));
      sa_[d].resize(size_t(n));
    }
    slin_.resize(size_t(n));
    sid_.resize(size_t(n));
    rho_prev_.resize(size_t(n));
    Real* const rho_prev = rho_prev_.data();
    const int32_t* const perm = perm_.data();
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int k = 0; k < n; ++k) {
      const int32_t i = perm[k];
      for (int d = 0; d < D; ++d) {
        sx_[d][k] = f.x[d][i];
        if (P::cell_relative) scell_[d][k] = f.cell[d][i];
        sv_[d][k] = f.v[d][i];
        sa_[d][k] = f.a[d][i];
      }
      slin_[k] = f.lin[i];
      sid_[k] = f.id[i];
      f.rho[k] = rho_prev[k] = Real(0);  // not carried: the density sums accumulate from zero
    }
    for (int d = 0; d < D; ++d) {
      hp_.x[d].swap(sx_[d]);
      if (P::cell_relative) hp_.cell[d].swap(scell_[d]);
      hp_.v[d].swap(sv_[d]);
      hp_.a[d].swap(sa_[d]);
    }
    hp_.lin.swap(slin_);
    hp_.id.swap(sid_);
    // p and dtc are recomputed from positions every step: no need to carry them along.
  }

  void report_non_finite() const {
    for (size_t i = 0; i < hp_.nf(); ++i) {
      bool ok = std::isfinite(double(hp_.rho[i])) && std::isfinite(double(hp_.dtc[i]));
      for (int d = 0; d < D; ++d) ok = ok && std::isfinite(double(hp_.a[d][i]));
      if (!ok)
        throw SolverError(fmt::format("fluid particle {} has a non-finite density or acceleration "
                                      "(density {})", hp_.id[i], double(hp_.rho[i])));
    }
    throw SolverError("non-finite value in the force evaluation");
  }

  GridFrame<D> g_;
  Constants<Real, D> k_;
  double rho0_;
  int threads_ = 1;
  int ncells_ = 1;
  HostParticles<P, D> hp_;
  CellSorter sorter_;
  std::vector<int32_t> fstart_, bstart_, perm_;
  // Shadow copies of the moving fluid arrays: the reorder gathers into them, then they swap.
  std::vector<Coord> sx_[D];
  std::vector<int32_t> scell_[D];
  std::vector<Vel> sv_[D];
  std::vector<Real> sa_[D];
  std::vector<int32_t> slin_;
  std::vector<uint32_t> sid_;
  std::vector<Real> pr_, c_;  // p / rho^2 and sound speed of each fluid particle, this step
  // The from-previous-layer accumulators of the symmetric sums (half_stencil.hpp); the own-layer
  // ones are rho, a and dtc themselves.
  std::vector<Real> rho_prev_, mu_prev_, a_prev_[D];
  PhaseTimes times_;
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
  throw std::invalid_argument(fmt::format("unknown precision '{}' (expected {})", precision, precision_names()));
}

}  // namespace gridsph
