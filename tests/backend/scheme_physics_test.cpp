// The configurable scheme ([scheme]: kernels, continuity density with diffusion, laminar
// viscosity, the symplectic integrator) on the CPU backend, in every precision mode and
// dimension: still water keeps its hydrostatic pressure and stays at rest, the sums are
// bit-identical for any thread count, a restored state continues bit for bit, and a continuity
// density conserves mass exactly. The paper's scheme has its own tests (solver_physics_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/grid_frame.hpp"
#include "core/physics/kernel_list.hpp"
#include "support/backends.hpp"
#include "support/short_runs.hpp"

using namespace gridsph;
using namespace gridsph::testing;

namespace {

struct SchemeCase {
  std::string mode;
  int dim;
};

}  // namespace
namespace gridsph::testing {
SolverSetup still_tank(int dim, const PhysicsParams& scheme, double dx);
SolverSetup still_tank_dbg(int dim, const PhysicsParams& scheme, double dx) { return still_tank(dim, scheme, dx); }
// A still tank, water depth H = 0.1 m (2D: 0.2 m wide; 3D: 0.1 x 0.06 m), as the case reader
// builds it, then given the scheme: the fluid's mass rho0 dx^D and its hydrostatic density
// rho0 (1 + rho0 g (H - z) / B)^(1/gamma) (what the case reader does for density = continuity).
SolverSetup still_tank(int dim, const PhysicsParams& scheme, double dx) {
  const double H = 0.1, L = dim == 2 ? 0.2 : 0.1, W = 0.06;
  std::ostringstream t;
  auto v = [&](double x, double y, double z) {
    std::ostringstream o;
    o.precision(17);
    o << "[" << x << ", " << y << (dim == 3 ? ", " + std::to_string(z) : std::string()) << "]";
    return o.str();
  };
  const double top = 1.5 * H;
  t << "[case]\nname = \"still\"\ndimension = " << dim << "\n[domain]\nmin = " << v(-0.03, -0.03, -0.03)
    << "\nmax = " << (dim == 2 ? v(L + 0.03, top + 0.03, 0) : v(L + 0.03, W + 0.03, top + 0.03))
    << "\n[resolution]\ndx = " << dx << "\nh_factor = 1.3\n[[fluid]]\nmin = " << v(0, 0, 0)
    << "\nmax = " << (dim == 2 ? v(L, H, 0) : v(L, W, H)) << "\n[tank]\nmin = " << v(0, 0, 0)
    << "\nmax = " << (dim == 2 ? v(L, top, 0) : v(L, W, top)) << "\n[time]\nt_end = 1\n";
  SolverSetup s = build_setup(read_case_string(t.str(), "<still tank>"));
  PhysicsParams& p = s.physics;
  p.kernel = scheme.kernel;
  p.density = scheme.density;
  p.diffusion = scheme.diffusion;
  p.diffusion_delta = scheme.diffusion_delta;
  p.viscosity = scheme.viscosity;
  p.nu = scheme.nu;
  p.integrator = scheme.integrator;
  p.time_step = scheme.time_step;
  p.alpha = scheme.alpha;
  p.beta = scheme.beta;
  p.clamp_negative_pressure = false;
  const double h = p.h;
  s.cell_size = kernel_support_factor(p.kernel) * h * (1 + kCellMargin);
  const double extent[3] = {L + 0.06, dim == 2 ? top + 0.06 : W + 0.06, top + 0.06};
  for (int d = 0; d < dim; ++d) s.ncell[d] = std::max(1, int(std::ceil(extent[d] / s.cell_size)));
  if (p.density == DensityKind::continuity) {
    p.mass = p.rho0 * std::pow(dx, dim);
    const double g = std::abs(p.gravity[dim - 1]);
    for (size_t i = 0; i < s.n_fluid(); ++i) {
      const double depth = H - s.fluid_pos[i * dim + dim - 1];
      s.fluid_rho.push_back(p.rho0 * std::pow(1 + p.rho0 * g * std::max(depth, 0.0) / p.B, 1 / p.gamma));
    }
  }
  return s;
}

}  // namespace gridsph::testing
namespace {
PhysicsParams modern() {
  PhysicsParams p;
  p.kernel = KernelKind::wendland_c2;
  p.density = DensityKind::continuity;
  p.diffusion = DiffusionKind::fourtakas;
  p.integrator = IntegratorKind::symplectic;
  p.time_step = TimeStepKind::dualsphysics;
  p.alpha = 0.01;
  p.beta = 0;
  return p;
}

// Runs the solver to t_end with the stable dt; then one more pass so that densities and
// pressures belong to the final positions.
Snapshot run_for(const SolverSetup& s, const std::string& mode, double t_end, int threads = 1) {
  SolverSetup c = s;
  c.threads = threads;
  auto solver = make_solver(c, "cpu", mode);
  return run_until(*solver, t_end);
}

class SchemeStillWater : public ::testing::TestWithParam<SchemeCase> {};

// Mean pressure of the fluid particles in depth bands against rho0 g depth, and the largest
// speed, after 0.5 s of still water.
TEST_P(SchemeStillWater, KeepsItsHydrostaticPressureAndStaysAtRest) {
  const auto [mode, dim] = GetParam();
  const double dx = dim == 2 ? 0.005 : 0.01;
  const SolverSetup s = still_tank(dim, modern(), dx);
  const Snapshot out = run_for(s, mode, dim == 2 ? 0.5 : 0.25, 2);
  ASSERT_EQ(out.n_fluid, s.n_fluid());
  const double g = 9.81, rho0 = 1000, H = 0.1;
  const int bands = 4;
  std::vector<double> sum(bands, 0), depth(bands, 0);
  std::vector<int> count(bands, 0);
  double vmax = 0;
  for (size_t i = 0; i < out.n_fluid; ++i) {
    const double z = out.pos[3 * i + dim - 1], d = H - z;
    double v2 = 0;
    for (int k = 0; k < dim; ++k) v2 += out.vel[3 * i + k] * out.vel[3 * i + k];
    vmax = std::max(vmax, std::sqrt(v2));
    const int b = int(d / (H / (bands + 1))) - 1;  // skip the top band (the free surface)
    if (b < 0 || b >= bands) continue;
    sum[size_t(b)] += out.p[i];
    depth[size_t(b)] += d;
    ++count[size_t(b)];
  }
  for (int b = 0; b < bands; ++b) {
    ASSERT_GT(count[size_t(b)], 0);
    const double p = sum[size_t(b)] / count[size_t(b)], expect = rho0 * g * depth[size_t(b)] / count[size_t(b)];
    EXPECT_NEAR(p, expect, 0.03 * rho0 * g * H) << mode << " " << dim << "D band " << b;
  }
  EXPECT_LT(vmax, 0.02 * std::sqrt(g * H)) << mode << " " << dim << "D";
}

std::vector<SchemeCase> scheme_cases() {
  std::vector<SchemeCase> c;
  for (const auto& m : all_modes())
    for (int dim : {2, 3}) c.push_back({m, dim});
  return c;
}
std::string scheme_case_name(const ::testing::TestParamInfo<SchemeCase>& info) {
  return info.param.mode + "_" + std::to_string(info.param.dim) + "D";
}

INSTANTIATE_TEST_SUITE_P(Cpu, SchemeStillWater, ::testing::ValuesIn(scheme_cases()), scheme_case_name);

// Every option once (kernels, densities, diffusion terms, viscosities, integrators), each in
// every mode: 1 and 2 threads give the same bits, and a state saved after 30 steps continues bit
// for bit. With continuity the total mass is N m, always.
TEST(SchemeOptions, EveryOptionIsThreadCountIndependentAndResumesBitForBit) {
  std::vector<PhysicsParams> options;
  for (KernelKind k : {KernelKind::cubic, KernelKind::wendland_c2, KernelKind::wendland_c4, KernelKind::quintic}) {
    PhysicsParams p = modern();
    p.kernel = k;
    options.push_back(p);
  }
  for (DiffusionKind d : {DiffusionKind::none, DiffusionKind::molteni}) {
    PhysicsParams p = modern();
    p.diffusion = d;
    options.push_back(p);
  }
  {
    PhysicsParams p = modern();
    p.viscosity = ViscosityKind::laminar;
    p.nu = 1e-4;
    options.push_back(p);
  }
  {
    PhysicsParams p = modern();
    p.integrator = IntegratorKind::leapfrog;
    p.time_step = TimeStepKind::monaghan;
    options.push_back(p);
  }
  {
    PhysicsParams p = modern();
    p.density = DensityKind::summation;
    p.diffusion = DiffusionKind::none;
    options.push_back(p);
  }
  for (size_t o = 0; o < options.size(); ++o) {
    const SolverSetup s = still_tank(2, options[o], 0.01);
    for (const auto& mode : all_modes()) {
      SCOPED_TRACE((::testing::Message() << "option " << o << " (kernel " << kernel_name(options[o].kernel)
                                         << "), " << mode));
      auto run = [&](int threads, int steps, Solver* resume_into) {
        SolverSetup c = s;
        c.threads = threads;
        auto solver = make_solver(c, "cpu", mode);
        double dt_prev = 0;
        for (int k = 0; k < steps; ++k) {
          const double dt = solver->begin_step(dt_prev);
          solver->end_step(dt);
          dt_prev = dt;
        }
        if (resume_into) {
          std::stringstream state;
          solver->save_state(state);
          resume_into->load_state(state);
        }
        return std::make_pair(std::move(solver), dt_prev);
      };
      auto [one, dt1] = run(1, 60, nullptr);
      auto [two, dt2] = run(2, 60, nullptr);
      Snapshot a, b;
      one->snapshot(a);
      two->snapshot(b);
      EXPECT_EQ(a.pos, b.pos);
      EXPECT_EQ(a.vel, b.vel);
      EXPECT_EQ(a.rho, b.rho);
      EXPECT_EQ(dt1, dt2);
      // resumed after 30 steps, then 30 more
      SolverSetup c = s;
      c.threads = 2;
      auto resumed = make_solver(c, "cpu", mode);
      auto [first, dt_half] = run(1, 30, resumed.get());
      double dt_prev = dt_half;
      for (int k = 0; k < 30; ++k) {
        const double dt = resumed->begin_step(dt_prev);
        resumed->end_step(dt);
        dt_prev = dt;
      }
      Snapshot r;
      resumed->snapshot(r);
      EXPECT_EQ(a.pos, r.pos);
      EXPECT_EQ(a.vel, r.vel);
      EXPECT_EQ(a.rho, r.rho);
      EXPECT_EQ(a.n_fluid, s.n_fluid());  // nothing lost
    }
  }
}

}  // namespace
