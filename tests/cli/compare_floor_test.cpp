// gridsph compare's measures for a chaotic flow: the time windows, the ensemble band, the
// perturbations of the floor, the precision error before chaos, and the floor and resume of a
// whole (very short) comparison.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "case/builtin_cases.hpp"
#include "case/case_reader.hpp"
#include "case/input_error.hpp"
#include "case/particle_builder.hpp"
#include "measure/compare_metrics.hpp"
#include "run/compare_run.hpp"
#include "run/perturbation.hpp"
#include "run/precision_error.hpp"
#include "support/short_runs.hpp"

namespace fs = std::filesystem;

namespace gridsph {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(CompareWindows, DefaultWidthGivesAboutTenWindows) {
  EXPECT_DOUBLE_EQ(default_window_width(0.3), 0.05);
  EXPECT_DOUBLE_EQ(default_window_width(0.45), 0.05);
  EXPECT_DOUBLE_EQ(default_window_width(1.0), 0.1);
  EXPECT_DOUBLE_EQ(default_window_width(3.0), 0.5);
  EXPECT_DOUBLE_EQ(default_window_width(100.0), 10.0);
  EXPECT_DOUBLE_EQ(default_window_width(0.02), 0.002);
  EXPECT_TRUE(std::isnan(default_window_width(0.0)));
}

TEST(CompareWindows, PreImpactThenConsecutive) {
  const auto w = compare_windows(0.3, 0.16, 0.05);
  ASSERT_EQ(w.size(), 7u);
  EXPECT_EQ(w[0].label, "pre_impact");
  EXPECT_DOUBLE_EQ(w[0].t_hi, 0.16);
  EXPECT_FALSE(w[0].include_hi);
  EXPECT_EQ(w[1].label, "0-0.05");
  EXPECT_EQ(w[6].label, "0.25-0.3");
  EXPECT_DOUBLE_EQ(w[6].t_hi, 0.3);
  const auto never = compare_windows(0.12, kNaN, 0.05);  // never reached the wall: the whole run
  ASSERT_EQ(never.size(), 4u);
  EXPECT_DOUBLE_EQ(never[0].t_hi, 0.12);
  EXPECT_TRUE(never[0].include_hi);
  EXPECT_DOUBLE_EQ(never[3].t_lo, 0.1);  // the last window ends at t_end
  EXPECT_DOUBLE_EQ(never[3].t_hi, 0.12);
}

TEST(CompareWindows, MetricsPerWindow) {
  GaugeSeries ref;
  ref.t = {0, 0.1, 0.2, 0.3, 0.4};
  ref.Z = {1, 2, 3, 4, 4};
  ref.H = {1, 1, 1, 1, 1};
  ref.E_kin = {0, 1, 2, 1, 1};
  ref.x_com = {0, 0, 0, 0, 0};
  GaugeSeries m = ref;
  m.Z = {9, 2.1, 3.2, 4.3, 4};
  m.E_kin[3] = 2;
  const auto w = window_metrics(m, ref, 1.0, compare_windows(0.4, 0.3, 0.2));
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0].n_times, 2u);  // pre_impact: 0.1, 0.2 (t = 0 and t_impact = 0.3 left out)
  EXPECT_NEAR(w[0].mse, (0.01 + 0.04) / 2, 1e-15);
  EXPECT_EQ(w[1].n_times, 2u);  // (0, 0.2]
  EXPECT_NEAR(w[1].mse, (0.01 + 0.04) / 2, 1e-15);
  EXPECT_EQ(w[2].n_times, 2u);  // (0.2, 0.4]
  EXPECT_NEAR(w[2].mse, 0.09 / 2, 1e-15);
  EXPECT_NEAR(w[2].mse_ekin_rel, 0.25 / 2, 1e-15);  // (2 - 1) / peak 2
  EXPECT_DOUBLE_EQ(w[2].mse_H, 0.0);
  const auto self = window_metrics(ref, ref, 1.0, compare_windows(0.4, 0.3, 0.2));
  for (const auto& x : self) EXPECT_EQ(x.mse, 0.0);
}

TEST(EnsembleBand, MinMaxAndFractionInside) {
  GaugeSeries a, b, c, mode;
  a.t = b.t = c.t = mode.t = {0, 1, 2, 3};
  a.Z = {1, 1.0, 2.0, 3.0};
  b.Z = {1, 1.2, 1.8, 3.1};
  c.Z = {1, 1.1, 2.1, kNaN};
  mode.Z = {1, 1.15, 2.5, 3.05};
  const GaugeBand band = ensemble_band({&a, &b, &c});
  EXPECT_DOUBLE_EQ(band.lo.Z[1], 1.0);
  EXPECT_DOUBLE_EQ(band.hi.Z[1], 1.2);
  EXPECT_DOUBLE_EQ(band.lo.Z[3], 3.0);  // a NaN member is left out
  EXPECT_DOUBLE_EQ(band.hi.Z[3], 3.1);
  const BandFractions f = inside_band(mode, band);
  EXPECT_EQ(f.n_times, 3u);
  EXPECT_DOUBLE_EQ(f.Z, 2.0 / 3.0);  // t = 1 and 3 inside, t = 2 outside
  EXPECT_TRUE(std::isnan(f.H));      // no H anywhere
  EXPECT_DOUBLE_EQ(inside_band(a, band).Z, 1.0);  // a member is inside its own band
}

TEST(PrecisionMetrics, RmsDistanceMatchesParticlesById) {
  Snapshot a, b;
  a.n_fluid = 4;
  a.id = {0, 1, 2, 3};
  a.pos = {0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0};
  b.n_fluid = 3;  // particle 1 was removed
  b.id = {0, 2, 3};
  b.pos = {0, 0, 0, 2, 0.3, 0, 3, 0, 0.4};
  size_t unmatched = 0;
  EXPECT_NEAR(rms_distance_by_id(a, b, 0.1, &unmatched), std::sqrt((0.09 + 0.16) / 3) / 0.1, 1e-12);
  EXPECT_EQ(unmatched, 1u);
  EXPECT_EQ(rms_distance_by_id(a, a, 0.1), 0.0);
}

TEST(PrecisionMetrics, ExponentialRate) {
  std::vector<double> t, y;
  for (int i = 0; i < 10; ++i) t.push_back(0.1 * i), y.push_back(2 * std::exp(3 * 0.1 * i));
  EXPECT_NEAR(exponential_rate(t, y), 3.0, 1e-12);
  EXPECT_TRUE(std::isnan(exponential_rate({1.0}, {1.0})));
  EXPECT_TRUE(std::isnan(exponential_rate({1.0, 2.0}, {0.0, 0.0})));  // no positive value
}

SolverSetup small_setup(double origin = 0) {
  return build_setup(read_case_string(testing::small_dam_break_toml(12, origin), "<small>"));
}

TEST(Perturbation, UlpMovesEveryFluidCoordinateByOneUlpThatFloatCannotSee) {
  const SolverSetup s0 = small_setup();
  SolverSetup s1 = s0, s2 = s0, none = s0;
  EXPECT_EQ(perturb_setup(s1, {PerturbationKind::kUlp, 1}), s0.fluid_pos.size());
  perturb_setup(s2, {PerturbationKind::kUlp, 2});
  EXPECT_EQ(perturb_setup(none, {PerturbationKind::kNone, 1}), 0u);
  EXPECT_EQ(none.fluid_pos, s0.fluid_pos);
  EXPECT_EQ(s1.boundary_pos, s0.boundary_pos);
  size_t ups = 0, float_same = 0, differ_12 = 0;
  const double inf = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < s0.fluid_pos.size(); ++i) {
    const double x = s0.fluid_pos[i], y = s1.fluid_pos[i];
    ASSERT_TRUE(y == std::nextafter(x, inf) || y == std::nextafter(x, -inf)) << i;
    ups += y > x;
    float_same += float(y) == float(x);
    differ_12 += s2.fluid_pos[i] != y;
  }
  const size_t n = s0.fluid_pos.size();
  EXPECT_GT(ups, n / 3);  // both directions
  EXPECT_LT(ups, 2 * n / 3);
  EXPECT_EQ(float_same, n);  // single (and grid's float offsets) would start from the same particles
  EXPECT_GT(differ_12, n / 3);  // each member its own pattern
}

TEST(Perturbation, ShiftTranslatesTheCase) {
  const CaseConfig c = read_case_string(testing::small_dam_break_toml(12), "<small>");
  const CaseConfig s = perturbed_case(c, {PerturbationKind::kShift, 3});
  EXPECT_DOUBLE_EQ(s.origin[0], 3e-9);
  EXPECT_DOUBLE_EQ(s.origin[1], 3e-9);
  EXPECT_EQ(perturbed_case(c, {PerturbationKind::kUlp, 3}).origin, c.origin);
  EXPECT_EQ(parse_perturbation("shift"), PerturbationKind::kShift);
  EXPECT_THROW(parse_perturbation("ulps"), InputError);
}

TEST(PrecisionError, DoubleAgainstItselfIsZeroOthersPositive) {
  CaseConfig c = read_case_string(testing::small_dam_break_toml(12), "<small>");
  c.run.threads = 1;
  PrecisionErrorOptions po;
  po.steps = 40;
  po.modes = {"double", "grid", "single"};
  po.floor = Perturbation{PerturbationKind::kUlp, 1};
  const PrecisionErrorResult r = run_precision_error(c, po);
  EXPECT_EQ(r.steps, 40);
  EXPECT_GT(r.dt, 0);
  EXPECT_LT(r.dt_exceeds_stable_step, 0);  // 0.9 x the first stable step stays stable
  ASSERT_EQ(r.step.size(), r.t.size());
  EXPECT_EQ(r.step.front(), 0);
  EXPECT_EQ(r.step.back(), 40);
  for (double v : r.find("double")->rms_dx) EXPECT_EQ(v, 0.0);
  const double grid = r.find("grid")->rms_end, single = r.find("single")->rms_end, floor = r.find("floor")->rms_end;
  EXPECT_GT(grid, 0);
  EXPECT_GT(single, grid);  // the ordering of the paper, before chaos
  EXPECT_GT(floor, 0);
  EXPECT_LT(floor, 1e-6 * grid);
  EXPECT_LT(single, 1e-3);
  EXPECT_TRUE(std::isfinite(r.find("grid")->rate_per_s));

  // Written and read back.
  const fs::path dir = fs::temp_directory_path() / ("gridsph_perr_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_precision_error(dir.string(), r);
  const PrecisionErrorResult back = read_precision_error(dir.string());
  EXPECT_EQ(back.steps, r.steps);
  EXPECT_EQ(back.find("grid")->rms_end, grid);
  EXPECT_EQ(back.find("grid")->rate_per_s, r.find("grid")->rate_per_s);
  fs::remove_all(dir);
}

// ---- Whole comparisons (coarse built-in dam break, a few hundredths of a second) ------------

const std::vector<std::string> kShort = {"resolution.dx=0.003571875", "time.t_end=0.03", "time.frame_every=0",
                                         "run.threads=1"};

fs::path temp_out(const std::string& name) {
  const fs::path out = fs::temp_directory_path() / ("gridsph_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CompareFloor, UnperturbedFloorIsExactlyZero) {
  const fs::path out = temp_out("floor_none");
  const CaseConfig cfg = read_case_string(default_case_toml(), "<builtin>", kShort);
  CompareOptions opt;
  opt.out_dir = out.string();
  opt.modes = {"grid"};
  opt.floor_perturbation = PerturbationKind::kNone;
  opt.precision_steps = 0;
  const CompareResult r = run_compare(cfg, opt);
  ASSERT_EQ(r.exit_code, 0);
  ASSERT_TRUE(r.has_floor);
  EXPECT_EQ(r.floor.status, "completed");
  EXPECT_EQ(r.floor.dev.mse, 0.0);
  EXPECT_EQ(r.floor.dev.max_abs_dev, 0.0);
  EXPECT_EQ(r.floor.dev.mse_H, 0.0);
  EXPECT_EQ(r.floor.dev.mse_ekin_rel, 0.0);
  EXPECT_EQ(r.floor.dev.mse_xcom, 0.0);
  for (const auto& w : r.floor.windows) EXPECT_EQ(w.mse, 0.0) << w.window.label;
  EXPECT_EQ(slurp(out / "floor" / "gauges.csv"), slurp(out / "double" / "gauges.csv"));  // bit for bit
  EXPECT_FALSE(r.perr.has_value());
  fs::remove_all(out);
}

TEST(CompareFloor, UlpFloorIsPositiveAndFiniteWithBandAndFiles) {
  const fs::path out = temp_out("floor_ulp");
  const CaseConfig cfg = read_case_string(default_case_toml(), "<builtin>", kShort);
  CompareOptions opt;
  opt.out_dir = out.string();
  opt.modes = {"grid", "single"};
  opt.ensemble = 2;
  opt.precision_steps = 30;
  const CompareResult r = run_compare(cfg, opt);
  ASSERT_EQ(r.exit_code, 0);
  ASSERT_EQ(r.members.size(), 2u);
  for (const auto& m : r.members) {
    EXPECT_EQ(m.status, "completed") << m.dir;
    // x_com is an exact sum (core/fluid_totals.hpp): over so short a run a member's one-ulp
    // perturbation can move it by less than its last bit, so it may equal double's.
    EXPECT_GE(m.dev.mse_xcom, 0.0) << m.dir;
    EXPECT_GT(m.dev.mse_ekin_rel, 0.0) << m.dir;
  }
  for (double v : {r.floor.dev.mse, r.floor.dev.mse_H, r.floor.dev.mse_ekin_rel, r.floor.dev.mse_xcom})
    EXPECT_TRUE(std::isfinite(v) && v >= 0) << v;
  EXPECT_GT(r.floor.dev.mse_xcom, 0.0);
  // Long before chaos a mode's rounding is far above double's last bit.
  EXPECT_GT(r.row("single")->dev.mse_xcom, 1e6 * r.floor.dev.mse_xcom);
  ASSERT_TRUE(r.band.has_value());
  EXPECT_EQ(r.row("double")->band->Z, 1.0);
  ASSERT_TRUE(r.perr.has_value());
  EXPECT_EQ(r.perr->find("double")->rms_end, 0.0);
  EXPECT_GT(r.perr->find("floor")->rms_end, 0.0);
  // compare.csv: the old columns first and in order, the new ones after; a floor row.
  const std::string csv = slurp(out / "compare.csv");
  const auto cols = compare_csv_columns();
  EXPECT_EQ(cols[25], "dir");
  EXPECT_EQ(cols[26], "mse_rel_floor");
  EXPECT_EQ(csv.substr(0, csv.find('\n')).find("mode,backend,particles,steps,elapsed_s,particle_steps_per_s,mse,"
                                              "mse_pre_impact,max_abs_dev,elapsed_total_s"),
            0u);
  EXPECT_NE(csv.find("\nfloor,"), std::string::npos);
  for (const char* f : {"compare_windows.csv", "ensemble.csv", "band.csv", "precision_error.csv",
                        "precision_error.json", "report.md", "case.toml", "compare.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_TRUE(fs::exists(out / "floor_2" / "gauges.csv"));
  fs::remove_all(out);
}

TEST(CompareResume, InterruptedComparisonResumesToTheSameResult) {
  const CaseConfig cfg = read_case_string(default_case_toml(), "<builtin>", kShort);
  CompareOptions opt;
  opt.modes = {"grid"};
  opt.precision_steps = 20;
  const fs::path whole = temp_out("resume_whole"), parts = temp_out("resume_parts");
  opt.out_dir = whole.string();
  const CompareResult ref = run_compare(cfg, opt);
  ASSERT_EQ(ref.exit_code, 0);

  opt.out_dir = parts.string();
  opt.max_steps = 300;  // the double run stops after 300 steps, as if interrupted
  const CompareResult first = run_compare(cfg, opt);
  EXPECT_EQ(first.exit_code, 130);
  EXPECT_EQ(first.rows[0].status, "interrupted");
  EXPECT_EQ(first.rows[1].status, "not_run");
  EXPECT_TRUE(fs::exists(parts / "double" / "checkpoint.bin"));

  CaseConfig cfg2;
  const CompareOptions again = load_compare_for_resume(parts.string(), &cfg2);
  EXPECT_TRUE(again.resume);
  EXPECT_EQ(again.modes, (std::vector<std::string>{"double", "grid"}));
  EXPECT_EQ(again.precision_steps, 20);
  EXPECT_EQ(cfg2.time.t_end, cfg.time.t_end);
  const CompareResult second = run_compare(cfg2, again);
  ASSERT_EQ(second.exit_code, 0);
  for (const char* d : {"double", "grid", "floor"})
    EXPECT_EQ(slurp(parts / d / "gauges.csv"), slurp(whole / d / "gauges.csv")) << d;  // bit for bit
  EXPECT_EQ(second.row("grid")->dev.mse, ref.row("grid")->dev.mse);
  EXPECT_EQ(second.floor.dev.mse_xcom, ref.floor.dev.mse_xcom);
  EXPECT_EQ(second.rows[0].parts, 2);
  EXPECT_TRUE(second.rows[0].timing_complete);
  EXPECT_EQ(second.rows[0].steps, ref.rows[0].steps);

  // A part that never recorded its end (the process was killed) makes the timing incomplete;
  // runs that completed are kept as they are.
  nlohmann::json st;
  std::ifstream(parts / "compare_state.json") >> st;
  st["runs"]["grid"].push_back({{"finished", false}, {"loop_s", 0.0}, {"total_s", 0.0}, {"steps_this_run", 0},
                                {"status", ""}});
  std::ofstream(parts / "compare_state.json") << st.dump();
  const CompareResult third = run_compare(cfg2, again);
  ASSERT_EQ(third.exit_code, 0);
  EXPECT_FALSE(third.row("grid")->timing_complete);
  EXPECT_EQ(third.row("grid")->dev.mse, ref.row("grid")->dev.mse);
  fs::remove_all(whole);
  fs::remove_all(parts);
}

TEST(CompareRefused, SkipRefusedRecordsTheModeInsteadOfFailing) {
  std::vector<std::string> far = kShort;
  far.push_back("case.origin=[5715.0, 5715.0]");  // 1e5 a: single cannot resolve dx/10 there
  const CaseConfig cfg = read_case_string(default_case_toml(), "<builtin>", far);
  const fs::path out = temp_out("refused");
  CompareOptions opt;
  opt.out_dir = out.string();
  opt.modes = {"single", "grid"};
  opt.floor = false;
  opt.precision_steps = 10;
  EXPECT_THROW(run_compare(cfg, opt), InputError);
  opt.skip_refused = true;
  const CompareResult r = run_compare(cfg, opt);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.row("single")->status, "refused");
  EXPECT_NE(r.row("single")->message.find("single"), std::string::npos);
  EXPECT_TRUE(std::isnan(r.row("single")->dev.mse));
  EXPECT_EQ(r.row("grid")->status, "completed");
  EXPECT_EQ(r.perr->find("single"), nullptr);
  EXPECT_FALSE(fs::exists(out / "single"));
  fs::remove_all(out);
}

}  // namespace
}  // namespace gridsph
