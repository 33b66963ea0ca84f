// Solver behaviour on the CPU backend: conservation, rest, determinism, and the three precision
// modes against each other at the origin and far from it.
#include <gtest/gtest.h>

#include <random>

#include "core/grid_frame.hpp"

#include "support/short_runs.hpp"

using namespace gridsph;
using namespace gridsph::testing;

namespace {

// A free 2D cloud: perturbed lattice, random velocities, no gravity, no walls.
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

}  // namespace

TEST(Solver, FreeCloudConservesMomentum) {
  for (int dim : {2, 3})
    for (const char* prec : {"double", "single", "grid"}) {
      const SolverSetup s = free_cloud(dim);
      const Snapshot a = run_steps(s, prec, 1, 1e-5);
      const Snapshot b = run_steps(s, prec, 21, 1e-5);
      // Round-off bound per mode: float arithmetic in the forces for every mode but double.
      const double eps = std::string(prec) == "double" ? 1e-12 : 1e-6;
      for (int d = 0; d < dim; ++d)
        EXPECT_NEAR(total_momentum(a, d), total_momentum(b, d), eps * momentum_scale(a))
            << prec << " " << dim << "D axis " << d;
      // The run did something: velocities changed.
      double change = 0;
      for (size_t i = 0; i < a.n_fluid; ++i) change += std::abs(a.vel[3 * i] - b.vel[3 * i]);
      EXPECT_GT(change, 1e-3 * momentum_scale(a)) << prec;
    }
}

TEST(Solver, BitIdenticalForOneAndTwoThreads) {
  const SolverSetup s = build_setup(read_case_string(small_dam_break_toml(12), "<test>"));
  for (const char* prec : {"double", "single", "grid", "gridf"}) {
    const Snapshot a = run_steps(s, prec, 60, 0, 1);
    const Snapshot b = run_steps(s, prec, 60, 0, 2);
    EXPECT_EQ(a.pos, b.pos) << prec;
    EXPECT_EQ(a.vel, b.vel) << prec;
    EXPECT_EQ(a.rho, b.rho) << prec;
  }
}
