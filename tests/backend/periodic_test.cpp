// Periodic axes ([domain] periodic): the cell list wraps through the images a single process
// makes of itself (particles/periodic_exchange.hpp), in every precision mode, on every backend.
//   - A doubly periodic box of fluid in uniform motion, without gravity: every particle keeps the
//     interior's density (its neighbourhood is complete across the wraps), its velocity and its
//     id; after the flow has carried it across the box it is where the motion puts it, wrapped
//     into the box, and the snapshot shows it inside.
//   - Still water in a channel periodic along x between [[wall]] boxes: the walls' images across
//     the wrap hold the water near the seam as the walls hold it everywhere (it stays at rest and
//     its pressure does not depend on x), over 0.05 s.
//   - A run resumed from a checkpoint continues bit for bit; the thread count changes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <set>
#include <sstream>
#include <string>

#include "support/backends.hpp"
#include "support/short_runs.hpp"

using namespace gridsph;
using namespace gridsph::testing;

namespace {

constexpr double kL = 0.1, kDx = 0.005;  // the box: 20 x 20 particles, 7 x 7 search cells
constexpr double kU = 4.0, kV = 2.0;     // the uniform flow [m/s]
constexpr double kDt = 5e-5;             // 500 steps carry a particle once across in x, half in y

std::string box_toml(const std::string& extra_scheme = "", double lx = kL,
                     const std::string& periodic = "[true, true]") {
  std::ostringstream t;
  t.precision(17);
  t << "[case]\nname = \"periodic_box\"\ndimension = 2\n[domain]\nmin = [0, 0]\nmax = [" << lx << ", " << kL
    << "]\nperiodic = " << periodic << "\n[resolution]\ndx = " << kDx << "\nh_factor = 1.3\n[[fluid]]\nmin = [0, 0]\nmax = ["
    << lx << ", " << kL << "]\n[physics]\ngravity = [0, 0]\nc0 = 40\n[time]\nt_end = 1\n[scheme]\n" << extra_scheme
    << "\n";
  return t.str();
}

SolverSetup moving_box(const std::string& scheme = "") {
  SolverSetup s = build_setup(read_case_string(box_toml(scheme), "<periodic box>"));
  s.fluid_vel.assign(s.fluid_pos.size(), 0.0);
  for (size_t i = 0; i < s.n_fluid(); ++i) s.fluid_vel[2 * i] = kU, s.fluid_vel[2 * i + 1] = kV;
  return s;
}

// x wrapped into [0, L)
double wrap(double x) { return x - kL * std::floor(x / kL); }
// the distance between two points of the periodic box along one axis
double periodic_gap(double a, double b) {
  const double d = wrap(a - b);
  return std::min(d, kL - d);
}

class Periodic : public ::testing::TestWithParam<Combo> {};

TEST_P(Periodic, UniformFlowCrossesTheBoxUnchanged) {
  const Combo& c = GetParam();
  const SolverSetup s = moving_box();
  ASSERT_EQ(s.period[0], s.ncell[0]);
  ASSERT_EQ(s.period[1], s.ncell[1]);
  const int steps = 500;
  const double t = steps * kDt;
  const Snapshot snap = run_steps(s, c.mode, steps, kDt, 1, c.backend);
  ASSERT_EQ(snap.n_fluid, s.n_fluid());
  std::set<uint32_t> ids;
  // float positions (single; the grid modes' offsets) round at every drift
  const bool dbl = c.mode == "double";
  const double tol_x = dbl ? 1e-9 : 2e-5, tol_rho = dbl ? 1e-9 : 1e-2, tol_v = dbl ? 1e-7 : 1e-3;
  double worst_rho = 0, worst_v = 0, worst_x = 0;
  for (size_t k = 0; k < snap.n_fluid; ++k) {
    const uint32_t id = snap.id[k];
    ids.insert(id);
    for (int d = 0; d < 2; ++d) {
      EXPECT_GE(snap.pos[3 * k + d], 0.0) << "particle " << id << " is shown outside the box";
      EXPECT_LT(snap.pos[3 * k + d], kL) << "particle " << id << " is shown outside the box";
    }
    worst_rho = std::max(worst_rho, std::abs(snap.rho[k] - 1000.0));
    worst_v = std::max({worst_v, std::abs(snap.vel[3 * k] - kU), std::abs(snap.vel[3 * k + 1] - kV)});
    const double x0 = s.fluid_pos[2 * id], y0 = s.fluid_pos[2 * id + 1];
    worst_x = std::max({worst_x, periodic_gap(snap.pos[3 * k], x0 + kU * t), periodic_gap(snap.pos[3 * k + 1], y0 + kV * t)});
  }
  std::printf("%s: |rho - rho0| <= %.3g, |v - U| <= %.3g, position error <= %.3g m after %.3g s\n",
              describe(c).c_str(), worst_rho, worst_v, worst_x, t);
  EXPECT_EQ(ids.size(), s.n_fluid()) << "ids were lost or repeated at the wraps";
  EXPECT_LT(worst_rho, tol_rho) << "a neighbourhood is incomplete across a wrap (densities differ from rho0)";
  EXPECT_LT(worst_v, tol_v) << "the uniform flow was disturbed";
  EXPECT_LT(worst_x, tol_x) << "a particle is not where the flow carried it";
}

// A channel periodic along x, 0.2 m long, water 0.1 m deep on a [[wall]] box: at rest, with
// gravity.
SolverSetup still_channel() {
  std::ostringstream t;
  t.precision(17);
  const double L = 0.2, H = 0.1, w = 4 * kDx;
  t << "[case]\nname = \"still_channel\"\ndimension = 2\n[domain]\nmin = [0, " << -w << "]\nmax = [" << L << ", "
    << 1.5 * H + w << "]\nperiodic = [true, false]\n[resolution]\ndx = " << kDx
    << "\nh_factor = 1.3\n[[fluid]]\nmin = [0, 0]\nmax = [" << L << ", " << H << "]\n[[wall]]\nmin = [0, " << -w
    << "]\nmax = [" << L << ", 0]\n[time]\nt_end = 1\n[scheme]\npreset = \"modern\"\n";
  return build_setup(read_case_string(t.str(), "<still channel>"));
}

TEST_P(Periodic, StillWaterInAPeriodicChannelStaysAtRest) {
  const Combo& c = GetParam();
  const SolverSetup s = still_channel();
  auto solver = make_solver(s, c.backend, c.mode);
  const Snapshot snap = run_until(*solver, 0.05);
  ASSERT_EQ(snap.n_fluid, s.n_fluid());
  const double cg = std::sqrt(9.81 * 0.1);
  double vmax = 0;
  // pressure at one depth: the same near the seam (x < 2h or x > L - 2h) as in the middle
  double seam = 0, middle = 0;
  int n_seam = 0, n_middle = 0;
  for (size_t k = 0; k < snap.n_fluid; ++k) {
    vmax = std::max(vmax, std::hypot(snap.vel[3 * k], snap.vel[3 * k + 1]));
    const double x = snap.pos[3 * k], y = snap.pos[3 * k + 1];
    if (std::abs(y - 0.03) > kDx) continue;
    if (x < 2.6 * kDx || x > 0.2 - 2.6 * kDx) seam += snap.p[k], ++n_seam;
    if (std::abs(x - 0.1) < 2.6 * kDx) middle += snap.p[k], ++n_middle;
  }
  ASSERT_GT(n_seam, 0);
  ASSERT_GT(n_middle, 0);
  const double hydro = 1000 * 9.81 * 0.07;
  std::printf("%s: max speed %.3g sqrt(gH); p at depth 0.07 m: seam %.1f Pa, middle %.1f Pa, hydrostatic %.1f Pa\n",
              describe(c).c_str(), vmax / cg, seam / n_seam, middle / n_middle, hydro);
  EXPECT_LT(vmax, 0.02 * cg) << "the water moved (near the seam the walls' images are missing?)";
  EXPECT_NEAR(seam / n_seam, middle / n_middle, 0.02 * hydro) << "the seam's pressure differs from the middle's";
}

INSTANTIATE_TEST_SUITE_P(Backends, Periodic, ::testing::ValuesIn(backend_combos(all_modes())), combo_name);

// The same uniform flow with 1 and 2 threads, and resumed from a checkpoint halfway: bit for bit.
TEST(PeriodicCpu, ThreadsAndResumeChangeNothing) {
  const SolverSetup s = moving_box("preset = \"modern\"");
  for (const std::string mode : {"double", "grid"}) {
    const Snapshot one = run_steps(s, mode, 300, kDt, 1);
    const Snapshot two = run_steps(s, mode, 300, kDt, 2);
    ASSERT_EQ(one.pos, two.pos) << mode;
    ASSERT_EQ(one.vel, two.vel) << mode;
    ASSERT_EQ(one.rho, two.rho) << mode;

    auto step = [](Solver& solver, bool first) {
      solver.begin_step(first ? 0.0 : kDt);
      solver.end_step(kDt);
    };
    auto a = make_solver(s, "cpu", mode);
    for (int k = 0; k < 150; ++k) step(*a, k == 0);
    std::stringstream state;
    a->save_state(state);
    auto b = make_solver(s, "cpu", mode);
    b->load_state(state);
    for (int k = 150; k < 300; ++k) step(*b, false);
    Snapshot resumed;
    b->snapshot(resumed);
    EXPECT_EQ(resumed.pos, one.pos) << mode;
    EXPECT_EQ(resumed.vel, one.vel) << mode;
    EXPECT_EQ(resumed.rho, one.rho) << mode;
  }
}

// What a periodic axis refuses, with the key named.
TEST(PeriodicCase, RefusesWhatCannotWrap) {
  auto refused = [](const std::string& text) {
    try {
      read_case_string(text, "<case>");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_TRUE(refused(box_toml()).empty()) << refused(box_toml());
  const std::string odd = refused(box_toml("", 0.1025));  // 20.5 dx
  EXPECT_NE(odd.find("domain.periodic"), std::string::npos) << odd;
  EXPECT_NE(odd.find("whole number of dx"), std::string::npos) << odd;
  // 0.1 and 0.15 m: no common cell size of at least the support (0.013 m) divides both
  const std::string uneven = refused(box_toml("", 0.115));
  EXPECT_NE(uneven.find("whole number of search cells"), std::string::npos) << uneven;
  EXPECT_TRUE(refused(box_toml("", 0.115, "[true, false]")).empty());
  const std::string short_axis = refused(box_toml("", 0.03, "[true, false]"));
  EXPECT_NE(short_axis.find("at least 3 kernel supports"), std::string::npos) << short_axis;
  EXPECT_TRUE(refused(box_toml("preset = \"modern\"\nwalls = \"mdbc\"")).empty());  // their images copy their state
  const std::string one = refused(box_toml("", kL, "[true]"));
  EXPECT_NE(one.find("2 booleans"), std::string::npos) << one;
}

}  // namespace
