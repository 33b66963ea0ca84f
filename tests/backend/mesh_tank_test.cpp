// A dam break in a tank given as a mesh: one closed solid (tests/support/test_meshes.hpp
// open_tank, the shipped cases/meshes/tank.stl's shape) whose seams run along the cavity's edges
// and corners, where the surge hits.
// - No fluid particle gets through a seam: none ends inside a wall or beyond one, none is
//   removed, in every precision mode and on every backend of the program (the CUDA backend on the
//   emulated device in gridsph_tests_emu).
// - The same tank as a mesh and as a [tank] box gives the same wall particles, and a flow that
//   differs from the box's only as much as double differs from itself when its initial positions
//   move by one ulp (the chaos floor of gridsph compare): the wall particles come in another
//   order, so every wall sum rounds differently, and that is all.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "run/perturbation.hpp"
#include "support/backends.hpp"
#include "support/short_runs.hpp"
#include "support/test_meshes.hpp"

using namespace gridsph;
using namespace gridsph::testing;

namespace {

// Column a x a x 2a against the wall x = 0 in a tank 4a x a x 4a (open top), a = 0.05 m,
// dx = a / 6, 3 wall layers; the domain reaches whole numbers of dx below 0, so the mesh's
// lattice and the box tank's are one.
constexpr double kA = 0.05, kDx = kA / 6, kL = 4 * kA, kW = kA, kH = 4 * kA;

std::string mesh_tank_case(bool mesh) {
  std::ostringstream t;
  t.precision(17);
  t << "[case]\nname = \"mesh_tank\"\ndimension = 3\n[domain]\nmin = [" << -4 * kDx << ", " << -4 * kDx << ", "
    << -4 * kDx << "]\nmax = [" << kL + 4 * kDx << ", " << kW + 4 * kDx << ", " << 10 * kA
    << "]\n[resolution]\ndx = " << kDx << "\n[[fluid]]\nmin = [0, 0, 0]\nmax = [" << kA << ", " << kW << ", "
    << 2 * kA << "]\n[physics]\ngravity = [0.0, 0.0, -9.81]\n";
  if (mesh)
    t << "[[geometry]]\nname = \"tank\"\nfile = \"tank.stl\"\nrole = \"wall\"\nlayers = 3\n";
  else
    t << "[tank]\nmin = [0, 0, 0]\nmax = [" << kL << ", " << kW << ", " << kH << "]\nlayers = 3\n";
  return t.str();
}

struct MeshTank {
  std::filesystem::path dir = temp_folder("mesh_tank");
  MeshTank() { write_stl_binary((dir / "tank.stl").string(), open_tank(kL, kW, kH, 3 * kDx, 3 * kDx)); }
  ~MeshTank() { std::filesystem::remove_all(dir); }
  SolverSetup setup(bool mesh) const {
    return build_setup(read_case_string(mesh_tank_case(mesh), (dir / "case.toml").string()));
  }
};

// Runs to time t_end; returns the final state.
Snapshot run_to(const SolverSetup& s, const std::string& backend, const std::string& mode, double t_end) {
  auto solver = make_solver(s, backend, mode);
  double t = 0, dt_prev = 0;
  while (t < t_end) {
    const double dt = solver->begin_step(dt_prev);
    solver->end_step(dt);
    t += dt;
    dt_prev = dt;
  }
  Snapshot out;
  solver->snapshot(out);
  return out;
}

// Fluid particles inside a wall or beyond one: outside the cavity (0, L) x (0, W) x (0, ...).
size_t outside_cavity(const Snapshot& s) {
  size_t n = 0;
  for (size_t i = 0; i < s.n_fluid; ++i) {
    const double* p = &s.pos[3 * i];
    if (!(p[0] > 0 && p[0] < kL && p[1] > 0 && p[1] < kW && p[2] > 0)) ++n;
  }
  return n;
}

// The fluid positions by id (3 per particle).
std::vector<double> by_id(const Snapshot& s) {
  std::vector<double> x(3 * s.n_fluid);
  for (size_t i = 0; i < s.n_fluid; ++i)
    for (int d = 0; d < 3; ++d) x[3 * s.id[i] + d] = s.pos[3 * i + d];
  return x;
}

double rms_distance(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (size_t k = 0; k < a.size(); ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s / double(a.size() / 3));
}

TEST(MeshTank, HoldsTheBoxTanksWallParticles) {
  const MeshTank tank;
  const SolverSetup box = tank.setup(false), mesh = tank.setup(true);
  EXPECT_EQ(mesh.fluid_pos, box.fluid_pos);
  ASSERT_EQ(mesh.n_boundary(), box.n_boundary());
  auto sorted = [](const std::vector<double>& v) {
    std::vector<std::array<double, 3>> p(v.size() / 3);
    for (size_t i = 0; i < p.size(); ++i) p[i] = {v[3 * i + 2], v[3 * i + 1], v[3 * i]};
    std::sort(p.begin(), p.end());
    return p;
  };
  const auto b = sorted(box.boundary_pos), m = sorted(mesh.boundary_pos);
  for (size_t i = 0; i < b.size(); ++i)
    for (int d = 0; d < 3; ++d) ASSERT_NEAR(m[i][size_t(d)], b[i][size_t(d)], 1e-12 * kA) << i;
}

// At t = 0.2 s the surge (at the far wall from 0.1 s) has hit the far wall and climbed it.
TEST(MeshTank, FlowsLikeTheBoxTankWithinTheChaosFloor) {
  const MeshTank tank;
  const SolverSetup box = tank.setup(false), mesh = tank.setup(true);
  SolverSetup nudged = box;
  ASSERT_GT(perturb_setup(nudged, Perturbation{PerturbationKind::kUlp, 1}), 0u);
  const double t_end = 0.2;
  const auto x_box = by_id(run_to(box, "cpu", "double", t_end));
  const auto x_mesh = by_id(run_to(mesh, "cpu", "double", t_end));
  const auto x_floor = by_id(run_to(nudged, "cpu", "double", t_end));
  const double dev = rms_distance(x_mesh, x_box), floor = rms_distance(x_floor, x_box);
  std::printf("[ mesh tank ] t = %.2f s: RMS distance mesh - box %.3g m, the floor (1 ulp) %.3g m, ratio %.2f\n",
              t_end, dev, floor, dev / floor);
  EXPECT_GT(floor, 0);
  EXPECT_GT(dev, 0);  // the wall order differs, so the rounding does
  EXPECT_LT(dev, 3 * floor);
}

class MeshTankLeak : public ::testing::TestWithParam<Combo> {};

TEST_P(MeshTankLeak, LetsNothingThroughItsSeams) {
  const Combo c = GetParam();
  const MeshTank tank;
  const SolverSetup s = tank.setup(true);
  const Snapshot out = run_to(s, c.backend, c.mode, 0.3);
  double reach = 0, front = 0;
  for (size_t i = 0; i < out.n_fluid; ++i) {
    front = std::max(front, out.pos[3 * i]);
    if (out.pos[3 * i] > kL - kA) reach = std::max(reach, out.pos[3 * i + 2]);
  }
  const size_t outside = outside_cavity(out);
  std::printf("[ mesh tank ] %s t = 0.3 s: front at x = %.3f m, run-up on the far wall to %.3f m, %zu of %zu fluid "
              "particles in or beyond a wall\n",
              describe(c).c_str(), front, reach, outside, out.n_fluid);
  EXPECT_EQ(out.n_fluid, s.n_fluid());  // none removed
  EXPECT_GT(reach, 0.5 * kA);           // it has hit the far wall and climbed it (0.056 m measured)
  EXPECT_EQ(outside, 0u);
}

INSTANTIATE_TEST_SUITE_P(Modes, MeshTankLeak, ::testing::ValuesIn(backend_combos(all_modes(), {3})), combo_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(MeshTankLeak);

}  // namespace
