// A tank at rest stays at rest; the precision modes agree at the origin; far from the origin the
// computational grid keeps double's accuracy while single precision degrades.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "support/short_runs.hpp"

using namespace gridsph;
using namespace gridsph::testing;

namespace {

double max_speed(const Snapshot& s) {
  double m = 0;
  for (size_t i = 0; i < s.n_fluid; ++i)
    m = std::max(m, std::hypot(s.vel[3 * i], s.vel[3 * i + 1]));
  return m;
}

}  // namespace

// Hydrostatic tank (cases/hydrostatic_tank_2d.toml: 0.1 m of water, 25 x 25 particles).
// The lattice start has uniform density, so the column first settles by about 0.5 % of its
// depth (c0 = 10 sqrt(gH) allows ~1 % compression) and rings acoustically; viscosity damps it.
// After 0.2 s (20 acoustic crossings): speed below 4 % of sqrt(gH) (measured: about 3 % with the
// default free-slip walls, 1.5 % with physics.wall_viscosity),
// density within 1.5 % of the hydrostatic range, every particle inside the tank.
TEST(Solver, HydrostaticTankStaysAtRest) {
  const CaseConfig cfg = read_case_file(std::string(GRIDSPH_SOURCE_DIR) + "/cases/hydrostatic_tank_2d.toml");
  SolverSetup setup = build_setup(cfg);
  setup.threads = 1;  // tests run beside each other; the thread-count test is elsewhere
  for (const char* prec : {"double", "single", "grid"}) {
    auto solver = make_solver(setup, "cpu", prec);
    double t = 0, dt_prev = 0;
    while (t < 0.2) {
      const double dt = solver->begin_step(dt_prev);
      solver->end_step(dt);
      t += dt;
      dt_prev = dt;
    }
    solver->begin_step(dt_prev);  // densities and synchronised velocities at t
    Snapshot s;
    solver->snapshot(s);
    const double vref = std::sqrt(9.81 * 0.1);
    EXPECT_LT(max_speed(s), 0.04 * vref) << prec;
    std::printf("%s: max speed after 0.2 s = %.3g sqrt(gH)\n", prec, max_speed(s) / vref);
    double rho_min = 1e9, rho_max = 0;
    for (size_t i = 0; i < s.n_fluid; ++i) {
      const double x = s.pos[3 * i], y = s.pos[3 * i + 1];
      EXPECT_TRUE(x > 0 && x < 0.1 && y > 0 && y < 0.15) << prec << " particle " << i << " at " << x << ", " << y;
      // Interior particles only: the free-surface layer has a kernel deficit by construction.
      if (y < 0.1 - 2.6 * cfg.dx) {
        rho_min = std::min(rho_min, s.rho[i]);
        rho_max = std::max(rho_max, s.rho[i]);
      }
    }
    // Hydrostatic density at the bottom: rho0 (1 + rho0 g H / B)^(1/7) = rho0 * 1.00143.
    EXPECT_GT(rho_min, 1000 * 0.985) << prec;
    EXPECT_LT(rho_max, 1000 * 1.015) << prec;
  }
}

namespace {
struct ModeRun {
  Snapshot s;
};
// 400 fixed steps (t = 0.02 s) of the small dam break, dx = a/12, translated by `origin`.
Snapshot short_dam_break(const char* prec, double origin) {
  const SolverSetup setup = build_setup(read_case_string(small_dam_break_toml(12, origin), "<test>"));
  Snapshot s = run_steps(setup, prec, 400, 5e-5);
  for (size_t i = 0; i < s.size(); ++i) {  // back to the case frame
    s.pos[3 * i] -= origin;
    s.pos[3 * i + 1] -= origin;
  }
  return s;
}
}  // namespace

// At the origin every mode follows double closely over a short run: the differences are
// rounding differences grown by the flow. Tolerances (RMS position difference, in units of dx):
// grid/gridf 1e-3 dx, single 1e-3 dx.
TEST(Solver, ModesAgreeAtTheOrigin) {
  const double dx = 0.05715 / 12;
  const Snapshot ref = short_dam_break("double", 0.0);
  for (const char* prec : {"single", "grid", "gridf"}) {
    const double e = rms_position_difference(ref, short_dam_break(prec, 0.0)) / dx;
    EXPECT_LT(e, 1e-3) << prec;
    EXPECT_GT(e, 0.0) << prec;  // they do differ: the modes are really different arithmetic
  }
}

// Translated by 1e4 a (571 m): single precision's position spacing there (6e-5 m) is 1/80 of
// dx, so positions and pair vectors carry large rounding errors; the grid stores small offsets
// and keeps its accuracy. Assert the ordering: grid within 3x its error at the origin (plus a
// floor of 1e-6 dx), single at least 10x worse than grid.
TEST(Solver, FarFromOriginGridKeepsAccuracySingleDegrades) {
  const double dx = 0.05715 / 12, far = 1e4 * 0.05715;
  const Snapshot ref0 = short_dam_break("double", 0.0);
  const Snapshot ref_far = short_dam_break("double", far);
  const double e_grid0 = rms_position_difference(ref0, short_dam_break("grid", 0.0)) / dx;
  const double e_single0 = rms_position_difference(ref0, short_dam_break("single", 0.0)) / dx;
  const double e_grid = rms_position_difference(ref_far, short_dam_break("grid", far)) / dx;
  const double e_single = rms_position_difference(ref_far, short_dam_break("single", far)) / dx;
  // double itself is translation-invariant to its own rounding
  EXPECT_LT(rms_position_difference(ref0, ref_far) / dx, 1e-6);
  EXPECT_LT(e_grid, 3 * e_grid0 + 1e-6) << "grid far " << e_grid << " origin " << e_grid0;
  EXPECT_GT(e_single, 10 * e_grid) << "single far " << e_single << " grid far " << e_grid;
  EXPECT_GT(e_single, 10 * e_single0);
  RecordProperty("grid_origin", std::to_string(e_grid0));
  RecordProperty("single_origin", std::to_string(e_single0));
  RecordProperty("grid_far", std::to_string(e_grid));
  RecordProperty("single_far", std::to_string(e_single));
  std::printf("RMS position error / dx vs double: origin grid %.3g single %.3g; far grid %.3g single %.3g\n",
              e_grid0, e_single0, e_grid, e_single);
}

// The 2D dam break in every mode, through the impact on the far wall (t = 0.25 s, T = 4.6) at
// dx = a/16: every run completes, no particle is lost, and the front reaches the far wall.
TEST(Solver, DamBreakThroughWallImpactInEveryMode) {
  const double a = 0.05715;
  for (const char* prec : {"double", "single", "grid", "gridf"}) {
    SolverSetup setup = build_setup(read_case_string(small_dam_break_toml(16), "<test>"));
    setup.threads = 1;
    auto solver = make_solver(setup, "cpu", prec);
    double t = 0, dt_prev = 0;
    while (t < 0.25) {  // a particle leaving the domain or a non-finite value throws SolverError
      const double dt = solver->begin_step(dt_prev);
      solver->end_step(dt);
      t += dt;
      dt_prev = dt;
    }
    Snapshot s;
    solver->snapshot(s);
    double x_max = 0;
    for (size_t i = 0; i < s.n_fluid; ++i) {
      const double x = s.pos[3 * i], y = s.pos[3 * i + 1];
      EXPECT_TRUE(x > 0 && x < 4 * a && y > 0) << prec << " particle " << i << " outside the tank";
      x_max = std::max(x_max, x);
    }
    EXPECT_GT(x_max, 4 * a - a / 16) << prec << ": the front did not reach the far wall";
  }
}
