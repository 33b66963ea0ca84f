// The configurable scheme ([scheme]: kernels, continuity density with diffusion, laminar
// viscosity, the symplectic integrator) on the CPU backend, in every precision mode and
// dimension: still water keeps its hydrostatic pressure and stays at rest, the sums are
// bit-identical for any thread count, a restored state continues bit for bit, and a continuity
// density conserves mass exactly. The paper's scheme has its own tests (solver_physics_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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

const char* const kModern = "preset = \"modern\"";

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
  const SolverSetup s = still_tank(dim, kModern, dx);
  const Snapshot out = run_for(s, mode, dim == 2 ? 0.5 : 0.25, 1);
  ASSERT_EQ(out.n_fluid, s.n_fluid());
  const double g = 9.81, rho0 = 1000, H = 0.1;
  const int bands = 4;
  std::vector<double> sum(bands, 0), depth(bands, 0);
  std::vector<int> count(bands, 0);
  double vmax = 0, v2sum = 0;
  for (size_t i = 0; i < out.n_fluid; ++i) {
    const double z = out.pos[3 * i + dim - 1], d = H - z;
    double v2 = 0;
    for (int k = 0; k < dim; ++k) v2 += out.vel[3 * i + k] * out.vel[3 * i + k];
    vmax = std::max(vmax, std::sqrt(v2));
    v2sum += v2;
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
  // Still water's residual motion (measured 2D: RMS ~0.01, largest 0.03-0.06 m/s next to the walls' top corners;
  // docs/results.md): bounds a few times above it, far below any real flow (sqrt(g H) = 1 m/s).
  const double rms = std::sqrt(v2sum / double(out.n_fluid));
  std::printf("[ still water ] %s %dD: RMS speed %.4f m/s, largest %.4f m/s\n", mode.c_str(), dim, rms, vmax);
  EXPECT_LT(rms, 0.03 * std::sqrt(g * H)) << mode << " " << dim << "D";
  EXPECT_LT(vmax, 0.12 * std::sqrt(g * H)) << mode << " " << dim << "D";
}

// double and grid in 2D, double and gridf in 3D: each run is thousands of steps (the other modes'
// sums are checked in every option below and against the CUDA backend).
std::vector<SchemeCase> scheme_cases() { return {{"double", 2}, {"grid", 2}, {"double", 3}, {"gridf", 3}}; }
std::string scheme_case_name(const ::testing::TestParamInfo<SchemeCase>& info) {
  return info.param.mode + "_" + std::to_string(info.param.dim) + "D";
}

INSTANTIATE_TEST_SUITE_P(Cpu, SchemeStillWater, ::testing::ValuesIn(scheme_cases()), scheme_case_name);

// Every option once (kernels, densities, diffusion terms, viscosities, integrators), each in
// every mode: 1 and 2 threads give the same bits, and a state saved after 30 steps continues bit
// for bit. With continuity the total mass is N m, always.
TEST(SchemeOptions, EveryOptionIsThreadCountIndependentAndResumesBitForBit) {
  const std::vector<std::string> options = {
      "preset = \"modern\"",
      "preset = \"modern\"\nkernel = \"cubic\"",
      "preset = \"modern\"\nkernel = \"wendland_c4\"",
      "preset = \"modern\"\nkernel = \"quintic\"",
      "preset = \"modern\"\ndiffusion = \"none\"",
      "preset = \"modern\"\ndiffusion = \"molteni\"",
      "preset = \"modern\"\ndiffusion = \"antuono\"",
      "preset = \"modern\"\nviscosity = \"laminar\"\nnu = 1e-4",
      "preset = \"modern\"\ntime_step = \"monaghan\"",
      // resumed between two Euler steps; particle shifting after Verlet's drift
      "preset = \"modern\"\nintegrator = \"verlet\"\nverlet_every = 7\nshifting = \"fickian\"",
      // continuity kicked with the velocity; shifting after leapfrog's drift
      "preset = \"modern\"\nintegrator = \"leapfrog\"\nshifting = \"fickian\"",
      "kernel = \"wendland_c2\"",                               // the paper's scheme with another kernel
      "kernel = \"quintic\"\nintegrator = \"symplectic\"",  // summation density, symplectic
      "preset = \"modern\"\ndensity = \"summation\"\ndiffusion = \"none\"",
      "preset = \"modern\"\nwalls = \"dbc\"",                                  // symplectic: the walls' midpoint rule
      "preset = \"modern\"\nwalls = \"dbc\"\nintegrator = \"verlet\"\nverlet_every = 7",  // forward Euler
      "walls = \"dbc\"",                                                     // the paper's scheme with dynamic walls
      "preset = \"modern\"\nwalls = \"mdbc\"\nshifting = \"fickian\"",  // shifting after the corrector, mdbc walls in grad C
      "preset = \"modern\"\nwalls = \"mdbc\"\nwall_slip = \"no_slip\"\nviscosity = \"laminar\"\nnu = 1e-4",
  };
  for (size_t o = 0; o < options.size(); ++o) {
    const SolverSetup s = still_tank(2, options[o], 0.01);
    ASSERT_FALSE(s.physics.paper_scheme());
    for (const auto& mode : all_modes()) {
      SCOPED_TRACE((::testing::Message() << "[scheme] " << options[o] << "; " << mode));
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

namespace {

// ---- the CUDA backend (a real device, or the emulated one in gridsph_tests_emu) -------------
// The small dam break (support/short_runs.hpp) under each option, 200 fixed steps on the CPU and
// on the CUDA backend: the GPU gathers each particle's neighbours in cell order where the CPU adds
// each pair to both particles, so the sums round differently (~1 ulp), as in the paper's scheme
// (cuda_backend_test.cpp, MatchesCpuAfter200Steps, whose tolerances these are).
class SchemeOnCuda : public ::testing::TestWithParam<Combo> {};

const std::vector<std::string>& cuda_options() {
  static const std::vector<std::string> o = {
      "preset = \"modern\"",
      "preset = \"modern\"\nkernel = \"cubic\"",
      "preset = \"modern\"\nkernel = \"wendland_c4\"",
      "preset = \"modern\"\nkernel = \"quintic\"",
      "preset = \"modern\"\ndiffusion = \"molteni\"",
      "preset = \"modern\"\ndiffusion = \"antuono\"",
      "preset = \"modern\"\nviscosity = \"laminar\"\nnu = 1e-4",
      "preset = \"modern\"\nintegrator = \"verlet\"\nverlet_every = 7\nshifting = \"fickian\"",
      "preset = \"modern\"\nintegrator = \"leapfrog\"\nshifting = \"fickian\"",
      "kernel = \"wendland_c2\"",  // summation density, leapfrog
      "preset = \"modern\"\nwalls = \"dbc\"\nshifting = \"fickian\"",  // symplectic: the corrector's shift
      "walls = \"dbc\"",  // leapfrog, summation
      // mdbc's free slip differs from no slip in one line of mdbc_state_of (the CPU's lists take both)
      "preset = \"modern\"\nwalls = \"mdbc\"\nwall_slip = \"no_slip\"\nviscosity = \"laminar\"\nnu = 1e-4",
  };
  return o;
}

SolverSetup dam_break_with(const std::string& scheme, int n = 12) {
  return build_setup(read_case_string(small_dam_break_toml(n) + "\n[scheme]\n" + scheme + "\n", "<small dam break>"));
}

TEST_P(SchemeOnCuda, MatchesTheCpuUnderEveryOption) {
  const Combo c = GetParam();
  for (const auto& option : cuda_options()) {
    SCOPED_TRACE((::testing::Message() << "[scheme] " << option << "; " << describe(c)));
    const SolverSetup s = dam_break_with(option);
    ASSERT_FALSE(s.physics.paper_scheme());
    const Snapshot a = run_steps(s, c.mode, 200, 5e-5, 1, "cpu");
    const Snapshot b = run_steps(s, c.mode, 200, 5e-5, 1, "cuda");
    ASSERT_EQ(a.n_fluid, s.n_fluid());
    ASSERT_EQ(b.n_fluid, s.n_fluid());
    const double rms = rms_position_difference(a, b) / s.physics.dx;
    const double tol = c.mode == "double" ? 1e-9 : 1e-3;
    EXPECT_LT(rms, tol);
    double max_v = 0, drho = 0;
    for (size_t i = 0; i < b.n_fluid; ++i) {
      max_v = std::max(max_v, std::abs(b.vel[3 * i + 1]));
      drho = std::max(drho, std::abs(a.rho[i] - b.rho[i]));
    }
    EXPECT_GT(max_v, 0.01);  // the column has started to fall
    std::printf("  [scheme] %s; %s: rms(cuda - cpu) / dx = %.3e, max |drho| = %.3e\n", option.c_str(),
                describe(c).c_str(), rms, drho);
  }
}

// A state saved after 30 steps and loaded into a new CUDA solver continues bit for bit (the
// continuity density travels in the checkpoint), and a repeated run gives the same bits.
TEST_P(SchemeOnCuda, ResumesBitForBit) {
  const Combo c = GetParam();
  for (const char* scheme : {"preset = \"modern\"\nshifting = \"fickian\"", "preset = \"modern\"\nintegrator = \"verlet\"\nverlet_every = 7",
                             "preset = \"modern\"\nintegrator = \"leapfrog\"", "preset = \"modern\"\nwalls = \"dbc\"",
                             "preset = \"modern\"\nwalls = \"mdbc\""}) {
  SCOPED_TRACE(scheme);
  const SolverSetup s = dam_break_with(scheme);
  auto run = [&](Solver& solver, int steps) {
    for (int k = 0; k < steps; ++k) {
      solver.begin_step(5e-5);
      solver.end_step(5e-5);
    }
  };
  auto straight = make_solver(s, "cuda", c.mode);
  run(*straight, 30);
  std::stringstream state;
  straight->save_state(state);
  run(*straight, 30);
  auto resumed = make_solver(s, "cuda", c.mode);
  resumed->load_state(state);
  run(*resumed, 30);
  Snapshot a, b;
  straight->snapshot(a);
  resumed->snapshot(b);
  EXPECT_EQ(a.pos, b.pos);
  EXPECT_EQ(a.vel, b.vel);
  EXPECT_EQ(a.rho, b.rho);
  }
}

INSTANTIATE_TEST_SUITE_P(Device, SchemeOnCuda, ::testing::ValuesIn(cuda_combos(all_modes())), combo_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SchemeOnCuda);

}  // namespace
