// The dam break's gauges as the solver measures them on its backend (measure/gauges.hpp,
// core/fluid_totals.hpp) against the host reference over the snapshot in double
// (tests/support/gauges_reference.hpp), for every backend and precision mode: the front and the
// column top bit for bit, the probes, the kinetic energy and the centre of mass to rounding. On
// the CPU the thread count changes no bit of a row.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/fluid_totals.hpp"
#include "measure/gauges.hpp"
#include "support/backends.hpp"
#include "support/gauges_reference.hpp"
#include "support/short_runs.hpp"

using namespace gridsph;
using namespace gridsph::testing;

namespace {

constexpr double kA = 0.05715;  // the small dam break's column width

struct Rows {
  std::vector<double> solver, reference;
};

GaugeSpec spec() {
  GaugeSpec g;
  g.a = kA;
  g.probes = {{"bulk", {0.3 * kA, 0.4 * kA, 0}}, {"floor", {0.9 * kA, 0.006, 0}}, {"air", {3 * kA, 2 * kA, 0}}};
  return g;
}

// `steps` steps of the small dam break (case origin `origin`), then the row the run loop would
// write and the reference's row over the snapshot of the same state.
Rows rows_after(const Combo& c, int steps, int threads, double origin = 0) {
  CaseConfig cfg = read_case_string(small_dam_break_toml(12, origin), "<small dam break>");
  cfg.gauges = spec();
  SolverSetup s = build_setup(cfg);
  s.threads = threads;
  auto solver = make_solver(s, c.backend, c.mode);
  double dt_prev = 0;
  for (int k = 0; k < steps; ++k) {
    const double dt = solver->begin_step(dt_prev);
    solver->end_step(dt);
    dt_prev = dt;
  }
  solver->begin_step(dt_prev);
  const GaugeContext ctx = make_gauge_context(cfg, s);
  MeasureSums sums;
  solver->measure(gauge_query(cfg.gauges, ctx), sums);
  Snapshot snap;
  solver->snapshot(snap);
  snap.t = 0.25;
  return {gauge_row(0.25, sums, cfg.gauges, ctx), reference_gauges(snap, cfg.gauges, ctx)};
}

double at(const std::vector<double>& row, const std::string& name) {
  const auto cols = gauge_columns(spec(), 2);
  for (size_t i = 0; i < cols.size(); ++i)
    if (cols[i] == name) return row.at(i);
  ADD_FAILURE() << "no column " << name;
  return NAN;
}

void expect_rows_agree(const Rows& r, const Combo& c, double float_tol = 1e-4) {
  ASSERT_EQ(r.solver.size(), r.reference.size());
  // The front and the column are maxima of the same doubles: equal bit for bit.
  for (const char* name : {"t", "T", "x_front", "Z", "h_column", "H"})
    EXPECT_EQ(at(r.solver, name), at(r.reference, name)) << name << ", " << describe(c);
  // The probes: the solver forms the pair vectors through the policy (float but in double).
  const double tol = c.mode == "double" ? 1e-9 : float_tol;
  for (const char* name : {"p_bulk", "p_floor"}) {
    const double ref = at(r.reference, name);
    ASSERT_FALSE(std::isnan(ref)) << name << ", " << describe(c);
    EXPECT_NEAR(at(r.solver, name), ref, tol * std::max(1.0, std::fabs(ref))) << name << ", " << describe(c);
  }
  EXPECT_TRUE(std::isnan(at(r.solver, "p_air"))) << describe(c);
  // The totals: exact sums against the reference's sums in order.
  const double e = at(r.reference, "E_kin");
  EXPECT_GT(e, 0);
  EXPECT_NEAR(at(r.solver, "E_kin"), e, 1e-12 * e) << describe(c);
  for (const char* name : {"x_com", "y_com"})
    EXPECT_NEAR(at(r.solver, name), at(r.reference, name), 1e-13 * kA) << name << ", " << describe(c);
}

class GaugeMeasureTest : public ::testing::TestWithParam<Combo> {};

TEST_P(GaugeMeasureTest, SolverRowMatchesTheSnapshotReference) {
  const Combo c = GetParam();
  const Rows r = rows_after(c, 600, 2);
  expect_rows_agree(r, c);
  // The surge has left the column: the front is ahead of it and the column has dropped.
  EXPECT_GT(at(r.solver, "Z"), 1.05) << describe(c);
  EXPECT_LT(at(r.solver, "H"), 0.99) << describe(c);
}

TEST_P(GaugeMeasureTest, FarFromTheOrigin) {
  const Combo c = GetParam();
  // 1 km out, a float position resolves 6e-5 m = dx / 80: single's probes (float pair vectors from
  // float positions) are off by about 1 %, the paper's point. The grid modes' are not.
  expect_rows_agree(rows_after(c, 100, 2, 1000.0), c, c.mode == "single" ? 3e-2 : 1e-4);
}

class GaugeThreadsTest : public ::testing::TestWithParam<Combo> {};

TEST_P(GaugeThreadsTest, ThreadCountChangesNoBit) {
  const Combo c = GetParam();
  const std::vector<double> one = rows_after(c, 100, 1).solver, two = rows_after(c, 100, 2).solver;
  ASSERT_EQ(one.size(), two.size());
  for (size_t k = 0; k < one.size(); ++k) {
    if (std::isnan(one[k])) EXPECT_TRUE(std::isnan(two[k])) << k;
    else EXPECT_EQ(one[k], two[k]) << gauge_columns(spec(), 2)[k];
  }
}

// The limbs add up exactly whatever the order, and give the value back to the last limb's unit.
TEST(FluidTotals, SplitSumsExactlyInAnyOrder) {
  const double v[] = {1.5, -2.25e-9, 3.0e-3, 7.0, -0.125, 1e-20, 123.456, -99.0};
  const int e = -20;
  int64_t fwd[kTotalLimbs] = {}, back[kTotalLimbs] = {};
  double plain = 0;
  for (int i = 0; i < 8; ++i) {
    int64_t l[kTotalLimbs], m[kTotalLimbs];
    split_exact(v[i], e, l);
    split_exact(v[7 - i], e, m);
    for (int k = 0; k < kTotalLimbs; ++k) fwd[k] += l[k], back[k] += m[k];
    plain += v[i];
    EXPECT_NEAR(join_exact(l, e), v[i], std::ldexp(1.0, e - 60) + 1e-16 * std::fabs(v[i]));
  }
  for (int k = 0; k < kTotalLimbs; ++k) EXPECT_EQ(fwd[k], back[k]);
  EXPECT_NEAR(join_exact(fwd, e), plain, 1e-13);
  // Keys keep the order of the doubles; key 0 is "none".
  const double xs[] = {-1e300, -2.5, -0.0, 0.0, 1e-300, 3.0, 1e300};
  for (int i = 0; i + 1 < 7; ++i) EXPECT_LE(max_key(xs[i]), max_key(xs[i + 1]));
  for (double x : xs) EXPECT_EQ(key_value(max_key(x)), x);
  EXPECT_EQ(key_value(0), -std::numeric_limits<double>::infinity());
}

INSTANTIATE_TEST_SUITE_P(AllModes, GaugeMeasureTest, ::testing::ValuesIn(backend_combos(all_modes())), combo_name);

INSTANTIATE_TEST_SUITE_P(AllModes, GaugeThreadsTest, ::testing::ValuesIn(cpu_combos(all_modes())), combo_name);

}  // namespace
