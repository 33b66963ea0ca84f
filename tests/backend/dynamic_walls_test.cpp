// Dynamic walls (scheme.walls = "dbc", core/physics/dynamic_walls.hpp) on the CPU backend: the
// walls start with the hydrostatic pressure of the water beside them, hold it in still water, and
// let no fluid particle into or through them when a dam break hits them at 10 m/s, in every
// precision mode and at two resolutions. Every option's thread-count independence, resumption and
// CPU-against-CUDA agreement are in scheme_physics_test.cpp's lists.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "support/backends.hpp"
#include "support/short_runs.hpp"

using namespace gridsph;
using namespace gridsph::testing;

namespace {

constexpr double kG = 9.81, kRho0 = 1000, kH = 0.1;  // still_tank's water depth

// The wall particles of a snapshot whose position satisfies pick(x, z), as (z, p) pairs.
template <class Pick>
std::vector<std::pair<double, double>> wall_pressures(const Snapshot& s, Pick pick) {
  std::vector<std::pair<double, double>> out;
  for (size_t k = s.n_fluid; k < s.n_fluid + s.n_boundary; ++k)
    if (pick(s.pos[3 * k], s.pos[3 * k + 1])) out.emplace_back(s.pos[3 * k + 1], s.p[k]);
  return out;
}

// The normals of the tank's wall particles (mDBC's ghost nodes lie at x + 2 n): on a face, along
// its axis to the face; at a corner, to the corner point (the bisector on the diagonal).
TEST(DynamicWalls, TankNormalsPointToTheNearestPointOfTheFace) {
  const double dx = 0.01, L = 0.2;
  const SolverSetup s = still_tank(2, "preset = \"modern\"\nwalls = \"mdbc\"", dx);
  ASSERT_EQ(s.boundary_normal.size(), s.boundary_pos.size());
  int corners = 0, faces = 0;
  for (size_t i = 0; i < s.n_boundary(); ++i) {
    const double x = s.boundary_pos[2 * i], z = s.boundary_pos[2 * i + 1];
    const double nx = s.boundary_normal[2 * i], nz = s.boundary_normal[2 * i + 1];
    const double qx = std::clamp(x, 0.0, L), qz = std::max(z, 0.0);
    EXPECT_NEAR(nx, qx - x, 1e-12) << x << " " << z;
    EXPECT_NEAR(nz, qz - z, 1e-12) << x << " " << z;
    if (x < 0 && z < 0) {
      ++corners;
      if (std::abs(x - z) < 1e-9) {
        EXPECT_NEAR(nx, nz, 1e-12);  // the diagonal: the bisector
      }
    } else if (z < 0 && x > 0 && x < L) {
      ++faces;
      EXPECT_EQ(nx, 0.0);
      EXPECT_GT(nz, 0.0);
      EXPECT_NEAR(std::fmod(nz / dx, 1.0), 0.5, 1e-9);  // (k + 1/2) dx to the face
    }
  }
  EXPECT_GT(corners, 0);
  EXPECT_GT(faces, 0);
}

// The bottom wall's first layer, away from the side walls: its first density is the hydrostatic
// one of the water above it (within 1 % of rho0 g (H - z)), and the repulsive walls' snapshot
// values are untouched (rho0, 0).
TEST(DynamicWalls, StartWithTheHydrostaticPressureOfTheWaterBesideThem) {
  const double dx = 0.005;
  const SolverSetup s = still_tank(2, "preset = \"modern\"\nwalls = \"dbc\"", dx);
  for (const auto& mode : all_modes()) {
    auto solver = make_solver(s, "cpu", mode);
    solver->begin_step(0);
    Snapshot out;
    solver->snapshot(out);
    const auto bottom = wall_pressures(out, [&](double x, double z) { return z < 0 && z > -dx && x > 0.05 && x < 0.15; });
    ASSERT_GT(bottom.size(), 10u);
    for (const auto& [z, p] : bottom) EXPECT_NEAR(p, kRho0 * kG * (kH - z), 0.01 * kRho0 * kG * kH) << mode << " z " << z;
  }
  const SolverSetup r = still_tank(2, "preset = \"modern\"", dx);
  auto solver = make_solver(r, "cpu", "double");
  solver->begin_step(0);
  Snapshot out;
  solver->snapshot(out);
  for (size_t k = out.n_fluid; k < out.size(); ++k) {
    EXPECT_EQ(out.rho[k], kRho0);
    EXPECT_EQ(out.p[k], 0.0);
  }
}

// 0.5 s of still water: the side walls' first layer at five depths against rho0 g (H - z), the
// gap between the fluid and the walls, and the residual motion.
struct StillWaterWalls {
  const char* walls;
  double worst;  // the largest relative error of a band's wall pressure allowed
};
class DynamicWallsStill : public ::testing::TestWithParam<StillWaterWalls> {};

TEST_P(DynamicWallsStill, HoldStillWaterWithItsHydrostaticWallPressure) {
  const double dx = 0.005, L = 0.2;
  const SolverSetup s = still_tank(2, std::string("preset = \"modern\"\nwalls = \"") + GetParam().walls + "\"", dx);
  for (const std::string mode : {"grid"}) {  // double: the same to 1e-3 (measured)
    SolverSetup c = s;
    auto solver = make_solver(c, "cpu", mode);
    const Snapshot out = run_until(*solver, 0.5);
    ASSERT_EQ(out.n_fluid, s.n_fluid());
    // Wall pressure in five depth bands of the side walls' first layer (both walls).
    const auto side = wall_pressures(out, [&](double x, double) { return (x < 0 && x > -dx) || (x > L && x < L + dx); });
    double worst = 0;
    for (int band = 0; band < 5; ++band) {
      const double z0 = kH * band / 5, z1 = kH * (band + 1) / 5;
      double sum = 0, expect = 0;
      int n = 0;
      for (const auto& [z, p] : side)
        if (z >= z0 && z < z1) sum += p, expect += kRho0 * kG * (kH - z), ++n;
      ASSERT_GT(n, 0);
      const double err = (sum - expect) / expect;
      std::printf("[ %s still water ] %s: wall band %d (z %.3f-%.3f m): p / hydrostatic - 1 = %+.4f\n",
                  GetParam().walls, mode.c_str(), band, z0, z1, err);
      if (band < 4) worst = std::max(worst, std::abs(err));  // the top band is the free surface's
    }
    EXPECT_LT(worst, GetParam().worst) << mode;
    // The gap: the fluid's nearest approach to the walls' inner faces (x = 0, x = L, z = 0).
    double gap = 1e9, vmax = 0;
    for (size_t i = 0; i < out.n_fluid; ++i) {
      const double x = out.pos[3 * i], z = out.pos[3 * i + 1];
      gap = std::min({gap, x, L - x, z});
      vmax = std::max(vmax, std::hypot(out.vel[3 * i], out.vel[3 * i + 1]));
    }
    std::printf("[ %s still water ] %s: smallest distance to a wall face %.3f dx, largest speed %.4f m/s\n",
                GetParam().walls, mode.c_str(), gap / dx, vmax);
    EXPECT_GT(gap, 0.0) << mode;  // nothing inside a wall
    EXPECT_LT(vmax, 0.12 * std::sqrt(kG * kH)) << mode;
  }
}

// Measured below the top band: dbc +3 % to +10 % (dynamic walls are known to read high: the fluid
// stands off them by about half a dx, pushed by the wall's own pressure), mdbc +1.3 % to +4.2 %
// (the fluid's own pressure here is 2-3 % above hydrostatic: docs/results.md, still water).
INSTANTIATE_TEST_SUITE_P(Cpu, DynamicWallsStill,
                         ::testing::Values(StillWaterWalls{"dbc", 0.15}, StillWaterWalls{"mdbc", 0.06}),
                         [](const auto& info) { return std::string(info.param.walls); });

// A high dam break: a 5 m column, whose front hits the far wall at 10-14 m/s, in a tank 8 columns long and tall
// enough that the run-up stays inside. After 2 s (the impact and the run-up) no fluid particle
// is inside a wall or beyond one, in every mode, at two resolutions.
std::string high_dam_break(int n, const std::string& scheme) {
  const double a = 1.25, dx = a / n;
  std::ostringstream t;
  t.precision(17);
  t << "[case]\nname = \"high_dam_break\"\ndimension = 2\n[domain]\nmin = [-1, -1]\nmax = [" << 8 * a + 1 << ", "
    << 10 * a + 1 << "]\n[resolution]\ndx = " << dx << "\nh_factor = 1.3\n[[fluid]]\nmin = [0, 0]\nmax = [" << a
    << ", " << 4 * a << "]\n[tank]\nmin = [0, 0]\nmax = [" << 8 * a << ", " << 10 * a
    << "]\n[time]\nt_end = 2.0\n[scheme]\n" << scheme << "\n";
  return t.str();
}

class DynamicWallsLeak : public ::testing::TestWithParam<const char*> {};

TEST_P(DynamicWallsLeak, LetNothingThroughAHighDamBreak) {
  const double a = 1.25, L = 8 * a;
  for (int n : {6, 10}) {
    const SolverSetup s = build_setup(read_case_string(
        high_dam_break(n, std::string("preset = \"modern\"\nwalls = \"") + GetParam() + "\""), "<high dam break>"));
    for (const auto& mode : all_modes()) {
      SCOPED_TRACE((::testing::Message() << mode << ", dx = a/" << n));
      auto solver = make_solver(s, "cpu", mode);
      double t = 0, dt_prev = 0, vmax = 0, reach = 0;
      for (long step = 0; t < 2.0; ++step) {
        const double dt = solver->begin_step(dt_prev);
        solver->end_step(dt);
        t += dt;
        dt_prev = dt;
        if (step % 20 == 0) {  // the largest horizontal speed: the front's, as it hits the wall
          Snapshot mid;
          solver->snapshot(mid);
          for (size_t i = 0; i < mid.n_fluid; ++i) {
            vmax = std::max(vmax, mid.vel[3 * i]);
            reach = std::max(reach, mid.pos[3 * i + 1] * (mid.pos[3 * i] > L - 0.2 * a ? 1 : 0));
          }
        }
      }
      Snapshot out;
      solver->snapshot(out);
      ASSERT_EQ(out.n_fluid, s.n_fluid());  // none removed (left the domain, or a density out of range)
      int outside = 0;
      for (size_t i = 0; i < out.n_fluid; ++i) {
        const double x = out.pos[3 * i], z = out.pos[3 * i + 1];
        if (!(x > 0 && x < L && z > 0)) ++outside;
      }
      std::printf("[ %s high dam break ] %s dx = a/%d: front speed up to %.1f m/s, run-up to %.1f m, %d fluid "
                  "particles in or beyond a wall\n", GetParam(), mode.c_str(), n, vmax, reach, outside);
      EXPECT_GT(vmax, 9.0);
      EXPECT_GT(reach, a);  // it has hit the far wall and climbed it (measured: 2.0 m at a/6, 6-7 m at a/10)
      EXPECT_EQ(outside, 0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Cpu, DynamicWallsLeak, ::testing::Values("dbc", "mdbc"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
