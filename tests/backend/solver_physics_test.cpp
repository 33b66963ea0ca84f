// The physics on every backend of this test program and in every precision mode: conservation,
// rest, the modes against each other at the origin and far from it, the dam break through its
// impact. One test body per property, parameterised by backend x mode (x dimension), each checked
// against analytic facts or against double on the same backend (model: Ginkgo's one test body
// per backend).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/grid_frame.hpp"
#include "support/backends.hpp"
#include "support/short_runs.hpp"
#include "support/source_files.hpp"

using namespace gridsph;
using namespace gridsph::testing;

namespace {

class Physics : public ::testing::TestWithParam<Combo> {};
class Momentum : public ::testing::TestWithParam<Combo> {};
class ModeVsDouble : public ::testing::TestWithParam<Combo> {};

// A free cloud: perturbed lattice, random velocities, no gravity, no walls.
SolverSetup free_cloud(int dim) {
  SolverSetup s;
  s.dim = dim;
  const double dx = 0.01, h = 1.3 * dx;
  s.physics.dx = dx;
  s.physics.h = h;
  s.physics.rho0 = 1000;
  s.physics.mass = 1000 * std::pow(dx, dim);
  s.physics.c0 = 10;
  s.physics.B = 100 * 1000 / 7.0;
  s.physics.phi = 0.1 * h;
  s.physics.clamp_negative_pressure = false;
  s.cell_size = 2 * h * (1 + kCellMargin);
  const int n = dim == 2 ? 20 : 8;
  for (int d = 0; d < dim; ++d) {
    s.grid_origin[d] = -0.2;
    s.ncell[d] = int(0.6 / s.cell_size) + 1;
  }
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> jitter(-0.1 * dx, 0.1 * dx), vel(-0.5, 0.5);
  const int total = dim == 2 ? n * n : n * n * n;
  for (int k = 0; k < total; ++k) {
    int r = k;
    for (int d = 0; d < dim; ++d) {
      s.fluid_pos.push_back((r % n) * dx + jitter(rng));
      s.fluid_vel.push_back(vel(rng));
      r /= n;
    }
  }
  return s;
}

double total_momentum(const Snapshot& s, int d) {
  double m = 0;
  for (size_t i = 0; i < s.n_fluid; ++i) m += s.vel[3 * i + d];
  return m;
}
double momentum_scale(const Snapshot& s) {
  double m = 0;
  for (size_t i = 0; i < s.n_fluid; ++i) m += std::abs(s.vel[3 * i]) + std::abs(s.vel[3 * i + 1]);
  return m;
}

double max_speed(const Snapshot& s) {
  double m = 0;
  for (size_t i = 0; i < s.n_fluid; ++i) m = std::max(m, std::hypot(s.vel[3 * i], s.vel[3 * i + 1]));
  return m;
}

// 400 fixed steps (t = 0.02 s) of the small dam break, dx = a/12, translated by `origin`, in the
// case frame.
Snapshot short_dam_break(const Combo& c, const std::string& mode, double origin) {
  const SolverSetup setup = build_setup(read_case_string(small_dam_break_toml(12, origin), "<test>"));
  Snapshot s = run_steps(setup, mode, 400, 5e-5, 1, c.backend);
  for (size_t i = 0; i < s.size(); ++i) {
    s.pos[3 * i] -= origin;
    s.pos[3 * i + 1] -= origin;
  }
  return s;
}

}  // namespace

// Newton's third law: every pair force is exactly antisymmetric in every mode, so the total
// momentum of a free cloud changes only by the rounding of the sums (bound: 1e-12 of the momentum
// scale in double, 1e-6 with float arithmetic in the forces).
TEST_P(Momentum, FreeCloudConservesMomentum) {
  const Combo c = GetParam();
  const SolverSetup s = free_cloud(c.dim);
  const Snapshot a = run_steps(s, c.mode, 1, 1e-5, 1, c.backend);
  const Snapshot b = run_steps(s, c.mode, 21, 1e-5, 1, c.backend);
  const double eps = c.mode == "double" ? 1e-12 : 1e-6;
  for (int d = 0; d < c.dim; ++d)
    EXPECT_NEAR(total_momentum(a, d), total_momentum(b, d), eps * momentum_scale(a)) << describe(c) << " axis " << d;
  // The run did something: velocities changed.
  double change = 0;
  for (size_t i = 0; i < a.n_fluid; ++i) change += std::abs(a.vel[3 * i] - b.vel[3 * i]);
  EXPECT_GT(change, 1e-3 * momentum_scale(a)) << describe(c);
}

// Hydrostatic tank (cases/hydrostatic_tank_2d.toml: 0.1 m of water, 25 x 25 particles).
// The lattice start has uniform density, so the column first settles by about 0.5 % of its
// depth (c0 = 10 sqrt(gH) allows ~1 % compression) and rings acoustically; viscosity damps it.
// After 0.2 s (20 acoustic crossings): speed below 4 % of sqrt(gH) (measured: about 3 % with the
// default free-slip walls), density within 1.5 % of the hydrostatic range, every particle inside
// the tank.
TEST_P(Physics, HydrostaticTankStaysAtRest) {
  const Combo c = GetParam();
  const CaseConfig cfg = read_case_file(source_file("cases/hydrostatic_tank_2d.toml"));
  SolverSetup setup = build_setup(cfg);
  setup.threads = 1;  // tests run beside each other; the thread-count test is elsewhere
  auto solver = make_solver(setup, c.backend, c.mode);
  const Snapshot s = run_until(*solver, 0.2);
  const double vref = std::sqrt(9.81 * 0.1);
  EXPECT_LT(max_speed(s), 0.04 * vref) << describe(c);
  std::printf("%s: max speed after 0.2 s = %.3g sqrt(gH)\n", describe(c).c_str(), max_speed(s) / vref);
  double rho_min = 1e9, rho_max = 0;
  int outside = 0;
  for (size_t i = 0; i < s.n_fluid; ++i) {
    const double x = s.pos[3 * i], y = s.pos[3 * i + 1];
    if (!(x > 0 && x < 0.1 && y > 0 && y < 0.15)) ++outside;
    // Interior particles only: the free-surface layer has a kernel deficit by construction.
    if (y < 0.1 - 2.6 * cfg.dx) {
      rho_min = std::min(rho_min, s.rho[i]);
      rho_max = std::max(rho_max, s.rho[i]);
    }
  }
  EXPECT_EQ(outside, 0) << describe(c);
  // Hydrostatic density at the bottom: rho0 (1 + rho0 g H / B)^(1/7) = rho0 * 1.00143.
  EXPECT_GT(rho_min, 1000 * 0.985) << describe(c);
  EXPECT_LT(rho_max, 1000 * 1.015) << describe(c);
}

// At the origin every mode follows double (on the same backend) closely over a short run: the
// differences are rounding differences grown by the flow, RMS below 1e-3 dx, and not zero (the
// modes really are different arithmetic).
TEST_P(ModeVsDouble, AgreesAtTheOrigin) {
  const Combo c = GetParam();
  const double dx = 0.05715 / 12;
  const double e = rms_position_difference(short_dam_break(c, "double", 0.0), short_dam_break(c, c.mode, 0.0)) / dx;
  std::printf("%s: RMS position difference to double after 400 steps = %.3g dx\n", describe(c).c_str(), e);
  EXPECT_LT(e, 1e-3) << describe(c);
  EXPECT_GT(e, 0.0) << describe(c);
}

// Translated by 1e4 a (571 m): single precision's position spacing there (6e-5 m) is 1/80 of
// dx, so positions and pair vectors carry large rounding errors; the grid modes store small
// offsets and keep their accuracy; double is translation-invariant to its own rounding.
//   double:     RMS(far - origin) < 1e-6 dx
//   grid, gridf: error against double far <= 3x the error at the origin + 1e-6 dx
//   single:     error far >= 10x its error at the origin, and >= 10x grid's error far
TEST_P(Physics, FarFromTheOrigin) {
  const Combo c = GetParam();
  const double dx = 0.05715 / 12, far = 1e4 * 0.05715;
  const Snapshot ref0 = short_dam_break(c, "double", 0.0);
  const Snapshot ref_far = short_dam_break(c, "double", far);
  if (c.mode == "double") {
    EXPECT_LT(rms_position_difference(ref0, ref_far) / dx, 1e-6);
    return;
  }
  const double e0 = rms_position_difference(ref0, short_dam_break(c, c.mode, 0.0)) / dx;
  const double e_far = rms_position_difference(ref_far, short_dam_break(c, c.mode, far)) / dx;
  std::printf("%s: RMS position error / dx vs double: origin %.3g, 1e4 a away %.3g\n", describe(c).c_str(), e0, e_far);
  RecordProperty("error_origin", std::to_string(e0));
  RecordProperty("error_far", std::to_string(e_far));
  if (c.mode == "single") {
    const double e_grid_far = rms_position_difference(ref_far, short_dam_break(c, "grid", far)) / dx;
    EXPECT_GT(e_far, 10 * e0) << describe(c);
    EXPECT_GT(e_far, 10 * e_grid_far) << describe(c) << " grid far " << e_grid_far;
  } else {
    EXPECT_LT(e_far, 3 * e0 + 1e-6) << describe(c);
  }
}

// The 2D dam break through the impact on the far wall (t = 0.25 s, T = 4.6) at dx = a/16: the
// run completes, no particle is lost, and the front reaches the far wall.
TEST_P(Physics, DamBreakThroughWallImpact) {
  const Combo c = GetParam();
  const double a = 0.05715;
  SolverSetup setup = build_setup(read_case_string(small_dam_break_toml(16), "<test>"));
  setup.threads = 1;
  auto solver = make_solver(setup, c.backend, c.mode);
  const Snapshot s = run_until(*solver, 0.25);
  double x_max = 0;
  int outside = 0;
  for (size_t i = 0; i < s.n_fluid; ++i) {
    const double x = s.pos[3 * i], y = s.pos[3 * i + 1];
    if (!(x > 0 && x < 4 * a && y > 0)) ++outside;
    x_max = std::max(x_max, x);
  }
  EXPECT_EQ(outside, 0) << describe(c) << ": particles outside the tank";
  EXPECT_GT(x_max, 4 * a - a / 16) << describe(c) << ": the front did not reach the far wall";
}

INSTANTIATE_TEST_SUITE_P(Backends, Momentum, ::testing::ValuesIn(backend_combos(all_modes(), {2, 3})), combo_name);
INSTANTIATE_TEST_SUITE_P(Backends, Physics, ::testing::ValuesIn(backend_combos(all_modes())), combo_name);
INSTANTIATE_TEST_SUITE_P(Backends, ModeVsDouble, ::testing::ValuesIn(backend_combos({"single", "grid", "gridf"})),
                         combo_name);

// The CPU backend's results do not depend on its thread count (its own property: the GPU's
// counterpart is the emulated device's shuffled schedule, tests/backend/cuda_backend_test.cpp).
// The threads' shares move with their measured speeds from step to step (thread_partition.hpp);
// 3 and 4 threads on this 2-core machine give shares that are uneven and change a lot.
TEST(CpuThreads, BitIdenticalForOneToFourThreads) {
  const SolverSetup s = build_setup(read_case_string(small_dam_break_toml(12), "<test>"));
  for (const auto& prec : all_modes()) {
    const Snapshot a = run_steps(s, prec, 60, 0, 1);
    for (int threads = 2; threads <= 4; ++threads) {
      const Snapshot b = run_steps(s, prec, 60, 0, threads);
      EXPECT_EQ(a.pos, b.pos) << prec << ", " << threads << " threads";
      EXPECT_EQ(a.vel, b.vel) << prec << ", " << threads << " threads";
      EXPECT_EQ(a.rho, b.rho) << prec << ", " << threads << " threads";
    }
  }
}
