#pragma once
// gridsph compare: one case run in several precision modes (double first, as the reference),
// timed, and compared at the same output times. Writes OUT/compare.csv and OUT/report.md.
//
// Layout of OUT: with repeat == 1 each mode runs in OUT/<mode>/; with repeat > 1 in
// OUT/<mode>/rep<k>/ (k = 1..repeat), the modes alternating (d g s d g s ...) so that a drift in
// the machine's load spreads over all of them. The deviations are measured on the first repeat.
//
// compare.csv, one row per mode, columns (the first nine fixed, the rest may grow):
//   mode, backend, particles (fluid + boundary), steps, elapsed_s (the simulation loop's wall
//   time, RunResult::wall_loop_s, the paper's "elapsed time"; median over the repeats),
//   particle_steps_per_s (steps * particles / elapsed_s), mse, mse_pre_impact, max_abs_dev
//   (see measure/compare_metrics.hpp), then elapsed_total_s (median whole run, setup and output
//   included), ratio_to_double (elapsed_s / elapsed_s of double), speedup_vs_double (its
//   inverse), mse_H, mse_ekin_rel, mse_xcom, n_times, n_pre_impact, t_impact, elapsed_min_s,
//   elapsed_max_s, repeats, fluid, boundary, threads, status (completed | failed | interrupted,
//   from run.json), dir (the run folder the deviations come from, relative to OUT).
#include <functional>
#include <string>
#include <vector>

#include "model/case_config.hpp"
#include "measure/compare_metrics.hpp"

namespace gridsph {

struct CompareOptions {
  std::vector<std::string> modes{"double", "grid", "single"};  // double is put first (added if absent)
  std::string out_dir = "compare";
  int repeat = 1;
  bool overwrite = false;       // replace an existing compare folder
  std::string reference_dir;    // compare against this run folder's gauges.csv instead of this double run
  std::function<void(const std::string&)> log;  // one line per run; null: silent
};

struct ModeRow {
  std::string mode, backend, status = "completed", dir;
  size_t fluid = 0, boundary = 0;
  int threads = 0;
  long long steps = 0;
  std::vector<double> loop_s, total_s;   // one per repeat
  double elapsed_s = 0, elapsed_total_s = 0, particle_steps_per_s = 0;
  double ratio_to_double = 0;
  DeviationMetrics dev;
  size_t particles() const { return fluid + boundary; }
};

struct CompareResult {
  std::vector<ModeRow> rows;   // in run order, double first
  int exit_code = 0;           // 0 all completed, 3 a run failed, 130 interrupted
  double a = 0, x_wall = 0, z_impact = 0;
  std::string reference;       // the reference run folder
};

// The modes in run order: duplicates dropped, double first (added if missing). Throws
// InputError for an unknown mode.
std::vector<std::string> compare_mode_order(const std::vector<std::string>& modes);

// The far wall for mse_pre_impact: tank.max[0] if the case has a tank, else domain.max[0].
double compare_far_wall_x(const CaseConfig& cfg);

// Runs everything and writes compare.csv and report.md into opt.out_dir.
CompareResult run_compare(const CaseConfig& cfg, const CompareOptions& opt);

// The header of compare.csv, and the files (also used by run_compare).
std::vector<std::string> compare_csv_columns();
void write_compare_csv(const std::string& path, const CompareResult& r);
std::string compare_report_md(const CompareResult& r, const CaseConfig& cfg, const CompareOptions& opt);

}  // namespace gridsph
