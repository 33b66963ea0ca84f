#pragma once
// gridsph compare: one case run in several precision modes (double first, as the reference),
// timed, and compared at the same output times. Writes OUT/compare.csv and OUT/report.md.
//
// Layout of OUT: with repeat == 1 each mode runs in OUT/<mode>/; with repeat > 1 in
// OUT/<mode>/rep<k>/ (k = 1..repeat), the modes alternating (d g s d g s ...) so that a drift in
// the machine's load spreads over all of them. The deviations are measured on the first repeat.
//
// The chaos floor (unless floor = false): the flow amplifies any rounding difference, so after
// about 0.08 s one run of a mode against one run of double is a sample of chaos, not a measure
// of precision. compare therefore also runs double perturbed by an amount no precision mode
// would notice (run/perturbation.hpp; default: every fluid position moved by one ulp) into
// OUT/floor/ and, with ensemble = K > 1, K - 1 more members into OUT/floor_<k>/. The floor is the
// mean over the members of their deviation from this comparison's double run, per observable
// and per time window; every mode's deviation is also given relative to it (a mode at the floor,
// ratio ~1, is as accurate as double for that flow). The members and double span a band (min to
// max of each gauge at each output time); each mode's fraction of output times inside it is
// reported. Before the flow turns chaotic the floor and the band are ulp-thin, so modes are far
// above and outside them: there the precision error ranks the modes.
//
// The precision error before chaos (precision_steps > 0): run/precision_error.hpp, the first N
// steps of every mode and double (and a perturbed double, "floor") in lockstep with one fixed
// dt; OUT/precision_error.csv/json.
//
// compare.csv, one row per mode (then a row "floor" when there is a floor), columns (the first
// nine fixed, the rest may grow; new ones are appended):
//   mode, backend, particles (fluid + boundary), steps, elapsed_s (the simulation loop's wall
//   time, RunResult::wall_loop_s, the paper's "elapsed time"; median over the repeats; a resumed
//   run sums its parts), particle_steps_per_s (steps * particles / elapsed_s), mse,
//   mse_pre_impact, max_abs_dev (see measure/compare_metrics.hpp), then elapsed_total_s (median
//   whole run, setup and output included), ratio_to_double (elapsed_s / elapsed_s of double),
//   speedup_vs_double (its inverse), mse_H, mse_ekin_rel, mse_xcom, n_times, n_pre_impact,
//   t_impact, elapsed_min_s, elapsed_max_s, repeats, fluid, boundary, threads, status
//   (completed | failed | interrupted from run.json; refused: the mode cannot represent the case,
//   with skip_refused; not_run; not_compared), dir (the run folder the deviations come from,
//   relative to OUT), then
//   mse_rel_floor, mse_pre_impact_rel_floor, mse_H_rel_floor, mse_ekin_rel_rel_floor,
//   mse_xcom_rel_floor (the metric / the floor's; the floor row: 1),
//   band_Z, band_H, band_ekin, band_xcom (fraction of the output times t > 0 inside the
//   ensemble band; double: 1; the floor row: each member inside the band of the others, mean),
//   perr_steps, perr_dt, perr_rms_dx (RMS distance to double after perr_steps fixed steps, in
//   dx), perr_rate_per_s (exponential growth rate), floor_perturbation (ulp | shift | none),
//   ensemble (K), parts (run_case calls that made the run, > 1 when resumed), timing (complete,
//   or incomplete: a part was killed before it could record its time), message.
// The floor row: mode "floor", the deviations are the mean over the K members (each against
// this comparison's double run, even with reference_dir); steps, elapsed and dir are member 1's.
//
// Other files: compare_windows.csv (per row, the floor and each member member_<k>, and time
// window: the metrics and their ratio to the floor's), ensemble.csv (per member: the deviations from double), band.csv (t, T and lo/hi of
// Z, H, E_kin, x_com), compare.json (the settings, for --resume), case.toml (the resolved case).
//
// Resuming: an interrupted comparison (SIGINT/SIGTERM: each run writes a checkpoint and stops;
// or killed: the runs' periodic checkpoints, time.checkpoint_interval) is continued with
// resume = true on the same OUT: the case comes from OUT/case.toml, the settings from
// OUT/compare.json; completed and failed runs are kept, interrupted ones continue from their
// checkpoint.bin (bit for bit), runs without a checkpoint start again.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "measure/compare_metrics.hpp"
#include "model/case_config.hpp"
#include "run/perturbation.hpp"
#include "run/precision_error.hpp"

namespace gridsph {

struct CompareOptions {
  std::vector<std::string> modes{"double", "grid", "single"};  // double is put first (added if absent)
  std::string out_dir = "compare";
  int repeat = 1;
  bool overwrite = false;       // replace an existing compare folder
  std::string reference_dir;    // compare against this run folder's gauges.csv instead of this double run
  bool floor = true;            // run the perturbed double(s)
  PerturbationKind floor_perturbation = PerturbationKind::kUlp;
  int ensemble = 1;             // perturbed double runs, member 1 being the floor run
  long long precision_steps = 400;  // the precision error's fixed steps; 0: none
  double precision_dt = 0;      // 0: time.dt if > 0, else 0.9 x double's stable step at t = 0
  double window = 0;            // width of the time windows [s]; 0: default_window_width(t_end)
  bool skip_refused = false;    // a mode that cannot represent the case is a row "refused", not an error
  bool resume = false;          // continue out_dir (see above); the other settings must be read from it
  long long max_steps = -1;     // every run stops after this many steps as if interrupted (tests; not kept)
  // Kept in compare.json for a resumed comparison's figures (gridsph compare does the plotting).
  bool plots = true;
  std::optional<double> plot_time;
  std::string validation;
  std::function<void(const std::string&)> log;  // one line per run; null: silent
};

struct ModeRow {
  std::string mode, backend, status = "not_run", dir, message;
  size_t fluid = 0, boundary = 0;
  int threads = 0;
  long long steps = 0;
  std::vector<double> loop_s, total_s;   // one per repeat
  double elapsed_s = 0, elapsed_total_s = 0, particle_steps_per_s = 0;
  double ratio_to_double = 0;
  int parts = 0;
  bool timing_complete = true;
  DeviationMetrics dev;
  std::vector<WindowMetrics> windows;    // per CompareResult::windows
  std::optional<BandFractions> band;
  size_t particles() const { return fluid + boundary; }
};

struct CompareResult {
  std::vector<ModeRow> rows;   // in run order, double first
  int exit_code = 0;           // 0 all completed, 3 a run failed, 130 interrupted
  double a = 0, x_wall = 0, z_impact = 0;
  std::string reference;       // the reference run folder
  std::string out_dir;
  // The floor (has_floor): the mean over the members, and each member.
  bool has_floor = false;
  PerturbationKind perturbation = PerturbationKind::kUlp;
  ModeRow floor;
  std::vector<ModeRow> members;
  std::vector<TimeWindow> windows;
  double window_width = 0;
  std::optional<GaugeBand> band;
  std::optional<PrecisionErrorResult> perr;
  const ModeRow* row(const std::string& mode) const {
    for (const auto& r : rows)
      if (r.mode == mode) return &r;
    return nullptr;
  }
};

// The modes in run order: duplicates dropped, double first (added if missing). Throws
// InputError for an unknown mode.
std::vector<std::string> compare_mode_order(const std::vector<std::string>& modes);

// The far wall for mse_pre_impact: tank.max[0] if the case has a tank, else domain.max[0].
double compare_far_wall_x(const CaseConfig& cfg);

// Runs everything and writes compare.csv and report.md into opt.out_dir.
CompareResult run_compare(const CaseConfig& cfg, const CompareOptions& opt);

// A comparison to resume: the case from out_dir/case.toml and the settings from
// out_dir/compare.json (resume = true, log unset). Throws InputError naming --resume when the
// folder is not a comparison that can be resumed.
CompareOptions load_compare_for_resume(const std::string& out_dir, CaseConfig* cfg);

// The header of compare.csv, and the files (also used by run_compare).
std::vector<std::string> compare_csv_columns();
void write_compare_csv(const std::string& path, const CompareResult& r);
std::string compare_report_md(const CompareResult& r, const CaseConfig& cfg, const CompareOptions& opt);

}  // namespace gridsph
