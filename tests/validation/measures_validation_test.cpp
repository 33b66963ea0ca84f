// The case file's measures ([[measure.*]], measure/NAME.csv) through the whole run: the run loop
// takes them from the solver at their rates and writes them, and what they read is checked against
// what the water must show.
//   - The shipped hydrostatic tank (cases/hydrostatic_tank_2d.toml) with the modern scheme, whose
//     continuity density starts hydrostatic: at t = 0 the pressure profile reads rho0 g (H - y)
//     within 1 % at every depth (measured within 0.01 %); after 1 s (settled) the three level gauges
//     read the filling height H within 0.5 dx (measured 0.01 dx) at every row after the first
//     0.2 s; and the pressure is the scheme's, which stands about 4 % above the hydrostatic one at
//     h = 1.3 dx: the SPH gradient of the Wendland kernel on the lattice sums to 0.974 of the
//     true one, so a 2.7 % steeper pressure balances gravity (printed; gated under 6 %).
//   - The same tank's [[measure.force]] on its right wall and floor, with each wall model: the
//     hydrostatic force and the water's weight (below).
//   - The dam break's impact on the far wall, sampled every step and every 5 ms by the same
//     sensor (an 5 mm face at the wall's foot): the every-step series shows a peak far above any
//     5 ms sample (measured 3083 against 1671 Pa), and where both sampled the same step they agree
//     to the bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <string>
#include <vector>

#include "case/case_reader.hpp"
#include "io/csv_writer.hpp"
#include "run/run_loop.hpp"
#include "support/source_files.hpp"

using namespace gridsph;
using gridsph::testing::source_file;
namespace fs = std::filesystem;

namespace {

fs::path run(const std::string& tag, const std::string& case_text_or_file, const std::vector<std::string>& sets,
             bool from_text) {
  const fs::path out = fs::temp_directory_path() / ("gridsph_measures_" + tag);
  CaseConfig cfg = from_text ? read_case_string(case_text_or_file, "<" + tag + ">", sets)
                             : read_case_file(case_text_or_file, sets);
  RunOptions opt;
  opt.out_dir = out.string();
  opt.overwrite = true;
  opt.quiet = true;
  const RunResult r = run_case(cfg, opt);
  EXPECT_EQ(r.status, "completed") << r.message;
  return out;
}

size_t column(const CsvTable& t, const std::string& name) {
  for (size_t i = 0; i < t.header.size(); ++i)
    if (t.header[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(MeasuresValidation, StillTankReadsItsHydrostaticPressureAndItsLevel) {
  const fs::path out = run("still", source_file("cases/hydrostatic_tank_2d.toml"),
                           {"scheme.preset=\"modern\"", "time.t_end=1.0", "time.frame_every=0", "run.threads=2"}, false);
  const double rho0 = 1000, g = 9.81, H = 0.1, dx = 0.004;
  const CsvTable prof = read_csv((out / "measure" / "pressure_profile.csv").string());
  ASSERT_GT(prof.rows.size(), 100u);
  for (int k = 0; k < 9; ++k) {
    const double y = 0.01 + 0.01 * k, want = rho0 * g * (H - y);
    const size_t c = column(prof, "p_" + std::to_string(k));
    const double start = prof.rows.front()[c], end = prof.rows.back()[c];
    std::printf("y = %.2f m: p %.1f Pa at t = 0 (%+.2f %%), %.1f Pa at t = 1 s (%+.2f %%); rho0 g (H - y) = %.1f Pa\n", y,
                start, 100 * (start / want - 1), end, 100 * (end / want - 1), want);
    EXPECT_NEAR(start, want, 0.01 * want) << "the initial hydrostatic pressure at y = " << y;
    EXPECT_NEAR(end, want, 0.06 * want) << "the settled pressure at y = " << y;
  }
  const CsvTable level = read_csv((out / "measure" / "level.csv").string());
  ASSERT_GT(level.rows.size(), 900u);  // every 1 ms
  double worst = 0;
  for (const auto& row : level.rows) {
    if (row[0] < 0.2) continue;
    for (size_t c = 2; c < row.size(); ++c) worst = std::max(worst, std::abs(row[c] - H));
  }
  std::printf("level gauges: largest |eta - H| after 0.2 s: %.3g dx\n", worst / dx);
  EXPECT_LT(worst, 0.5 * dx);
  const CsvTable floor = read_csv((out / "measure" / "floor_sensor.csv").string());
  EXPECT_EQ(floor.rows.back()[1] + 1, double(floor.rows.size())) << "every step has its row";
}

// [[measure.force]] on the shipped tank's right wall and floor under the modern scheme with each
// wall model, averaged over 0.5 .. 1 s (settled, the start-up sloshing decays): the right wall
// carries rho0 g H^2 / 2 = 49.05 N/m within 2 % (measured +0.13, +0.05, +0.05 % for repulsive,
// dbc, mdbc), the floor the water's weight, 98.1 N/m, within 1 % (+0.17, +0.06, +0.05 %).
TEST(MeasuresValidation, StillTankWallForcesAreHydrostatic) {
  const double rho0 = 1000, g = 9.81, H = 0.1, L = 0.1;
  for (const char* walls : {"repulsive", "dbc", "mdbc"}) {
    const fs::path out = run(std::string("force_") + walls, source_file("cases/hydrostatic_tank_2d.toml"),
                             {"scheme.preset=\"modern\"", std::string("scheme.walls=\"") + walls + "\"", "time.t_end=1.0",
                              "time.frame_every=0", "run.threads=2"},
                             false);
    auto mean_late = [&](const char* name, const char* col) {
      const CsvTable t = read_csv((out / "measure" / (std::string(name) + ".csv")).string());
      const size_t c = column(t, col);
      double sum = 0;
      int n = 0;
      for (const auto& row : t.rows)
        if (row[0] >= 0.5) sum += row[c], ++n;
      EXPECT_GT(n, 400) << name;
      return n ? sum / n : 0.0;
    };
    const double side = mean_late("right_wall", "Fx"), floor = mean_late("floor", "Fy");
    const double side_want = rho0 * g * H * H / 2, floor_want = -rho0 * g * H * L;
    std::printf("%s walls: right wall Fx %.3f N/m (%+.2f %% of rho0 g H^2 / 2), floor Fy %.3f N/m (%+.2f %% of the "
                "weight)\n",
                walls, side, 100 * (side / side_want - 1), floor, 100 * (floor / floor_want - 1));
    EXPECT_NEAR(side, side_want, 0.02 * side_want) << walls;
    EXPECT_NEAR(floor, floor_want, 0.01 * -floor_want) << walls;
  }
}

TEST(MeasuresValidation, DamBreakImpactPeakNeedsTheSensorRate) {
  const std::string sensors =
      "\n[[measure.point]]\nname = \"every_step\"\nat = [[0.2286, 0.0085]]\nface = \"disc\"\nface_size = 0.005\n"
      "face_normal = [-1.0, 0.0]\nevery_steps = 1\n"
      "[[measure.point]]\nname = \"every_5ms\"\nat = [[0.2286, 0.0085]]\nface = \"disc\"\nface_size = 0.005\n"
      "face_normal = [-1.0, 0.0]\nevery = 0.005\n";
  std::ifstream in(source_file("cases/dam_break_2d.toml"));
  std::stringstream text;
  text << in.rdbuf() << sensors;
  const fs::path out = run("impact", text.str(), {"time.t_end=0.25", "time.frame_every=0", "run.threads=2"}, true);
  const CsvTable fine = read_csv((out / "measure" / "every_step.csv").string());
  const CsvTable coarse = read_csv((out / "measure" / "every_5ms.csv").string());
  std::map<double, double> by_step;
  double peak_fine = 0, peak_coarse = 0, t_fine = 0, t_coarse = 0;
  for (const auto& r : fine.rows) {
    by_step[r[1]] = r[2];
    if (r[2] > peak_fine) peak_fine = r[2], t_fine = r[0];
  }
  int shared = 0;
  for (const auto& r : coarse.rows) {
    if (r[2] > peak_coarse) peak_coarse = r[2], t_coarse = r[0];
    ASSERT_TRUE(by_step.count(r[1])) << "step " << r[1];
    const double f = by_step[r[1]];
    EXPECT_TRUE((std::isnan(f) && std::isnan(r[2])) || f == r[2]) << "step " << r[1];
    ++shared;
  }
  std::printf("impact on the far wall: peak %.0f Pa at t = %.4f s sampled every step (%zu rows); %.0f Pa at t = %.3f s "
              "every 5 ms (%d rows)\n",
              peak_fine, t_fine, fine.rows.size(), peak_coarse, t_coarse, shared);
  EXPECT_GT(peak_fine, 1.3 * peak_coarse);
}


// A short run stopped and resumed through run_case (the path the sanitizer build checks: the
// Python tests, which do the same through the program, do not run there).
TEST(MeasureFiles, StoppedAndResumedRunWritesEachRowOnce) {
  const std::vector<std::string> sets = {"time.t_end=0.02", "time.frame_every=0", "run.threads=1"};
  const fs::path whole = run("files_whole", source_file("cases/hydrostatic_tank_2d.toml"), sets, false);
  const fs::path part = fs::temp_directory_path() / "gridsph_measures_files_part";
  CaseConfig cfg = read_case_file(source_file("cases/hydrostatic_tank_2d.toml"), sets);
  RunOptions opt;
  opt.out_dir = part.string();
  opt.overwrite = true;
  opt.quiet = true;
  opt.max_steps = 77;
  ASSERT_EQ(run_case(cfg, opt).status, "interrupted");
  opt.max_steps = -1;
  opt.resume = true;
  opt.overwrite = false;
  ASSERT_EQ(run_case(cfg, opt).status, "completed");
  for (const char* name : {"floor", "floor_sensor", "level", "pressure_profile", "right_wall"}) {
    const CsvTable a = read_csv((whole / "measure" / (std::string(name) + ".csv")).string());
    const CsvTable b = read_csv((part / "measure" / (std::string(name) + ".csv")).string());
    ASSERT_EQ(a.rows.size(), b.rows.size()) << name;
    for (size_t i = 0; i < a.rows.size(); ++i) EXPECT_EQ(a.rows[i], b.rows[i]) << name << " row " << i;
  }
}

}  // namespace
