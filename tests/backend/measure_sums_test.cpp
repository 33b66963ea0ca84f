// The measurements' sums taken on the solver's backend (model/measure_query.hpp,
// core/measure_sums.hpp) against a brute force over the snapshot in double, for every backend and
// precision mode: the kernel sums and Shepard sums at points spread over a small dam break (in the
// water, at its surface, at the walls, in the air, outside the domain) and the flow through a gate.
// On the CPU the thread count changes no bit of them.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/physics/kernel_list.hpp"
#include "core/measure_sums.hpp"
#include "support/backends.hpp"
#include "support/short_runs.hpp"

using namespace gridsph;
using namespace gridsph::testing;

namespace {

constexpr double kA = 0.05715;  // the small dam break's column width

struct Measured {
  MeasureSums sums;
  Snapshot snap;
};

// `steps` steps of the small dam break, then the state after begin_step, as the run loop measures it.
Measured measure_after(const Combo& c, int steps, int threads, const MeasureQuery& q) {
  SolverSetup s = build_setup(read_case_string(small_dam_break_toml(12), "<small dam break>"));
  s.threads = threads;
  auto solver = make_solver(s, c.backend, c.mode);
  double dt_prev = 0;
  for (int k = 0; k < steps; ++k) {
    const double dt = solver->begin_step(dt_prev);
    solver->end_step(dt);
    dt_prev = dt;
  }
  solver->begin_step(dt_prev);
  Measured m;
  solver->measure(q, m.sums);
  solver->snapshot(m.snap);
  return m;
}

MeasureQuery query() {
  MeasureQuery q;
  for (int i = 0; i <= 12; ++i)
    for (int j = 0; j <= 10; ++j) q.points.insert(q.points.end(), {-0.004 + i * 0.02, -0.004 + j * 0.02, 0.0});
  q.points.insert(q.points.end(), {1.0, 0.05, 0.0});  // outside the domain: zeros
  FlowGate g;  // a vertical segment across the column's foot, x = 0.8 a, normal +x
  g.centre[0] = 0.8 * kA, g.centre[1] = kA;
  g.normal[0] = 1, g.u[1] = 1;
  g.half_u = kA, g.half_thickness = 2 * (kA / 12);
  g.volume_quantum = 1e-14, g.mass_quantum = 1e-11;
  q.gates.push_back(g);
  ForcePart right;  // the tank's far wall
  right.lo[0] = 4 * kA, right.lo[1] = -0.02, right.hi[0] = 4 * kA + 0.02, right.hi[1] = 0.2;
  right.force_quantum = 1e-12, right.moment_quantum = 1e-14;
  ForcePart floor;  // and its floor
  floor.lo[0] = -0.02, floor.lo[1] = -0.02, floor.hi[0] = 0.25, floor.hi[1] = 0;
  floor.about[0] = 2 * kA;
  floor.force_quantum = 1e-12, floor.moment_quantum = 1e-14;
  q.parts = {right, floor};
  return q;
}

class MeasureSumsTest : public ::testing::TestWithParam<Combo> {};

TEST_P(MeasureSumsTest, PointAndGateSumsMatchABruteForceOverTheSnapshot) {
  const Combo c = GetParam();
  const MeasureQuery q = query();
  const Measured m = measure_after(c, 60, 2, q);
  const SolverSetup s = build_setup(read_case_string(small_dam_break_toml(12), "<small dam break>"));
  const double mass = s.physics.mass;
  const bool exact = c.mode == "double";
  const auto kern = CubicSpline<2, double>::make(s.physics.h);
  ASSERT_EQ(m.sums.points.size(), q.n_points() * kPointSums);
  int wet = 0;
  for (size_t k = 0; k < q.n_points(); ++k) {
    double want[kPointSums] = {};
    for (size_t j = 0; j < m.snap.n_fluid; ++j) {
      const double dx = q.points[3 * k] - m.snap.pos[3 * j], dy = q.points[3 * k + 1] - m.snap.pos[3 * j + 1];
      const double r2 = dx * dx + dy * dy;
      if (r2 >= kern.support2) continue;
      const double vw = mass / m.snap.rho[j] * kern.w(r2);
      want[0] += vw, want[1] += vw * m.snap.p[j], want[2] += vw * m.snap.rho[j];
      want[3] += vw * m.snap.vel[3 * j], want[4] += vw * m.snap.vel[3 * j + 1];
    }
    if (want[0] > 0.2) ++wet;
    const double* got = &m.sums.points[k * kPointSums];
    // the float modes evaluate W and the pair vector in float
    const double rel = exact ? 1e-10 : 2e-5;
    const double scale[kPointSums] = {1, 2000, 1000, 1, 1, 1};
    for (int v = 0; v < 5; ++v)
      EXPECT_NEAR(got[v], want[v], rel * scale[v] * (1 + want[0]))
          << describe(c) << ": point " << k << " (" << q.points[3 * k] << ", " << q.points[3 * k + 1] << "), sum " << v;
    EXPECT_EQ(got[5], 0.0);
  }
  EXPECT_GE(wet, 15) << "the points should reach into the water";
  // The gate: the same weights in double, each contribution rounded to its quantum.
  double want_q = 0, want_m = 0;
  int in = 0;
  for (size_t j = 0; j < m.snap.n_fluid; ++j) {
    Vec<2, double> y;
    y[0] = m.snap.pos[3 * j], y[1] = m.snap.pos[3 * j + 1];
    const double w = gate_weight<2>(q.gates[0], y);
    if (w == 0) continue;
    ++in;
    want_q += mass / m.snap.rho[j] * m.snap.vel[3 * j] * w;
    want_m += mass * m.snap.vel[3 * j] * w;
  }
  ASSERT_GT(in, 10);
  EXPECT_NEAR(double(m.sums.gates[0]) * q.gates[0].volume_quantum, want_q, in * q.gates[0].volume_quantum);
  EXPECT_NEAR(double(m.sums.gates[1]) * q.gates[0].mass_quantum, want_m, in * q.gates[0].mass_quantum);
  EXPECT_GT(want_q, 0) << "the column's foot should be moving out by then";
}

class MeasureThreadsTest : public ::testing::TestWithParam<Combo> {};

TEST_P(MeasureThreadsTest, ThreadCountChangesNoBit) {
  const Combo c = GetParam();
  const MeasureQuery q = query();
  const Measured one = measure_after(c, 30, 1, q), two = measure_after(c, 30, 2, q);
  EXPECT_EQ(one.sums.points, two.sums.points);
  EXPECT_EQ(one.sums.gates, two.sums.gates);
  EXPECT_EQ(one.sums.parts, two.sums.parts);
  EXPECT_NE(one.sums.parts[kPartSums + 1], 0) << "the water should press on the floor";
}

INSTANTIATE_TEST_SUITE_P(AllModes, MeasureSumsTest, ::testing::ValuesIn(backend_combos(all_modes())), combo_name);

INSTANTIATE_TEST_SUITE_P(AllModes, MeasureThreadsTest, ::testing::ValuesIn(cpu_combos(all_modes())), combo_name);

}  // namespace
