// gridsph compare: the deviation metrics (pure functions), and a very short comparison of the
// built-in dam break (coarse, 0.02 s) through the library and through the program.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <unistd.h>

#include "case/builtin_cases.hpp"
#include "case/case_reader.hpp"
#include "measure/compare_metrics.hpp"
#include "run/compare_run.hpp"

namespace fs = std::filesystem;

namespace gridsph {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(CompareMetrics, MseAndMaxDev) {
  const std::vector<double> a{1, 2, 3, 4}, b{1, 2.5, 3, 3};
  EXPECT_DOUBLE_EQ(mse_range(a, b, 0, 4), (0.25 + 1.0) / 4);
  EXPECT_DOUBLE_EQ(mse_range(a, b, 1, 3), 0.25 / 2);
  EXPECT_DOUBLE_EQ(max_abs_dev_range(a, b, 0, 4), 1.0);
  EXPECT_DOUBLE_EQ(mse_range(a, a, 0, 4), 0.0);
  EXPECT_TRUE(std::isnan(mse_range(a, b, 2, 2)));              // empty range
  EXPECT_DOUBLE_EQ(mse_range(a, {1, 2}, 0, 100), 0.0);          // clamped to the shorter
}

TEST(CompareMetrics, NanPolicy) {
  EXPECT_DOUBLE_EQ(mse_range({kNaN, 1}, {kNaN, 2}, 0, 2), 0.5);  // both NaN: equal
  EXPECT_TRUE(std::isnan(mse_range({kNaN, 1}, {0, 2}, 0, 2)));   // one NaN: NaN
  EXPECT_TRUE(std::isnan(max_abs_dev_range({1, 1}, {kNaN, 2}, 0, 2)));
}

TEST(CompareMetrics, ImpactIndexAndMedian) {
  EXPECT_EQ(impact_index({1, 2, 3.6, 3.2, 3.7}, 3.5), 2u);
  EXPECT_EQ(impact_index({1, 2, 3}, 3.5), 3u);
  EXPECT_DOUBLE_EQ(median({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(median({4, 1, 2, 3}), 2.5);
  EXPECT_TRUE(std::isnan(median({})));
}

TEST(CompareMetrics, CompareSeries) {
  GaugeSeries ref, m;
  ref.t = {0, 0.1, 0.2, 0.3, 0.4};
  ref.Z = {1, 2, 3, 3.6, 3.6};
  ref.H = {1, 0.9, 0.8, 0.7, 0.6};
  ref.E_kin = {0, 1, 2, 1, 0.5};
  ref.x_com = {0.5, 0.6, 0.7, 0.8, 0.9};
  m = ref;
  m.Z = {5, 2.1, 3.2, 3.6, 3.5};  // t = 0 is left out
  m.E_kin[2] = 1;
  m.x_com[4] = 1.9;
  const auto d = compare_series(m, ref, 2.0, 3.5);
  EXPECT_EQ(d.n_times, 4u);
  EXPECT_EQ(d.n_pre_impact, 2u);  // t = 0.1, 0.2; the reference reaches 3.5 at t = 0.3
  EXPECT_DOUBLE_EQ(d.t_impact, 0.3);
  EXPECT_NEAR(d.mse, (0.01 + 0.04 + 0 + 0.01) / 4, 1e-15);
  EXPECT_NEAR(d.mse_pre_impact, (0.01 + 0.04) / 2, 1e-15);
  EXPECT_NEAR(d.max_abs_dev, 0.2, 1e-15);
  EXPECT_DOUBLE_EQ(d.mse_H, 0.0);
  EXPECT_NEAR(d.mse_ekin_rel, 0.25 / 4, 1e-15);  // (1 - 2) / peak 2, squared, over 4 times
  EXPECT_NEAR(d.mse_xcom, 0.25 / 4, 1e-15);      // (1.9 - 0.9) / a = 0.5
  const auto self = compare_series(ref, ref, 2.0, 3.5);
  EXPECT_EQ(self.mse, 0.0);
  EXPECT_EQ(self.mse_pre_impact, 0.0);
  EXPECT_EQ(self.max_abs_dev, 0.0);
  GaugeSeries shifted = ref;
  shifted.t[2] += 1e-3;
  EXPECT_THROW(compare_series(shifted, ref, 2.0, 3.5), std::runtime_error);
}

TEST(CompareMetrics, ModeOrder) {
  EXPECT_EQ(compare_mode_order({"single", "grid"}), (std::vector<std::string>{"double", "single", "grid"}));
  EXPECT_EQ(compare_mode_order({"grid", "double", "grid"}), (std::vector<std::string>{"double", "grid"}));
  EXPECT_ANY_THROW(compare_mode_order({"quad"}));
}

const std::vector<std::string> kShort = {"resolution.dx=0.003571875", "time.t_end=0.02", "time.frame_every=0",
                                         "run.threads=1"};

std::map<std::string, std::map<std::string, std::string>> read_compare_csv(const fs::path& p,
                                                                           std::vector<std::string>* header) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  auto split = [](const std::string& s) {
    std::vector<std::string> v;
    std::stringstream ss(s);
    for (std::string f; std::getline(ss, f, ',');) v.push_back(f);
    return v;
  };
  *header = split(line);
  std::map<std::string, std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const auto f = split(line);
    std::map<std::string, std::string> r;
    for (size_t i = 0; i < header->size() && i < f.size(); ++i) r[(*header)[i]] = f[i];
    rows[r["mode"]] = r;
  }
  return rows;
}

TEST(Compare, ShortLibraryRun) {
  const fs::path out = fs::temp_directory_path() / ("gridsph_compare_lib_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const CaseConfig cfg = read_case_string(default_case_toml(), "<builtin>", kShort);
  CompareOptions opt;
  opt.out_dir = out.string();
  opt.modes = {"grid", "single"};
  const CompareResult r = run_compare(cfg, opt);
  ASSERT_EQ(r.exit_code, 0);
  ASSERT_EQ(r.rows.size(), 3u);
  EXPECT_EQ(r.rows[0].mode, "double");
  EXPECT_EQ(r.rows[0].dev.mse, 0.0);
  EXPECT_EQ(r.rows[0].dev.max_abs_dev, 0.0);
  EXPECT_EQ(r.rows[0].ratio_to_double, 1.0);
  for (const auto& m : r.rows) {
    EXPECT_EQ(m.status, "completed") << m.mode;
    EXPECT_GT(m.steps, 0) << m.mode;
    EXPECT_GT(m.particles(), 0u) << m.mode;
    EXPECT_TRUE(std::isfinite(m.dev.mse)) << m.mode;
    EXPECT_TRUE(std::isfinite(m.elapsed_s)) << m.mode;
    EXPECT_EQ(m.dev.n_times, 4u) << m.mode;  // t = 0.005 .. 0.02
  }
  EXPECT_TRUE(fs::exists(out / "double" / "gauges.csv"));
  EXPECT_TRUE(fs::exists(out / "report.md"));
  // A second comparison into the same folder needs overwrite.
  EXPECT_ANY_THROW(run_compare(cfg, opt));
  fs::remove_all(out);
}

TEST(Compare, ProgramWritesCompareCsv) {
  const fs::path out = fs::temp_directory_path() / ("gridsph_compare_cli_" + std::to_string(::getpid()));
  fs::remove_all(out);
  std::string cmd = std::string(GRIDSPH_BINARY) + " compare --quiet --modes double,grid,single --repeat 2 --t-end 0.01 --out " +
                    out.string();
  for (const auto& s : kShort)
    if (s.rfind("time.t_end", 0) != 0) cmd += " --set " + s;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::vector<std::string> header;
  const auto rows = read_compare_csv(out / "compare.csv", &header);
  const std::vector<std::string> first = {"mode", "backend", "particles", "steps", "elapsed_s",
                                          "particle_steps_per_s", "mse", "mse_pre_impact", "max_abs_dev"};
  ASSERT_GE(header.size(), first.size());
  EXPECT_EQ(std::vector<std::string>(header.begin(), header.begin() + long(first.size())), first);
  for (const char* m : {"double", "grid", "single"}) {
    ASSERT_TRUE(rows.count(m)) << m;
    const auto& r = rows.at(m);
    for (const char* c : {"particles", "steps", "elapsed_s", "particle_steps_per_s", "mse", "mse_pre_impact",
                          "max_abs_dev"})
      EXPECT_TRUE(std::isfinite(std::stod(r.at(c)))) << m << " " << c << " = " << r.at(c);
    EXPECT_EQ(r.at("repeats"), "2");
    EXPECT_TRUE(fs::exists(out / m / "rep2" / "run.json")) << m;
  }
  EXPECT_EQ(std::stod(rows.at("double").at("mse")), 0.0);
  EXPECT_EQ(std::stod(rows.at("double").at("max_abs_dev")), 0.0);
  fs::remove_all(out);
}

}  // namespace
}  // namespace gridsph
