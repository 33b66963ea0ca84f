// gridsph compare [CASE.toml] [options]: the case in several precision modes, double first as
// the reference, and perturbed double runs for the chaos floor; elapsed times and deviations of
// the surge front -> OUT/compare.csv, report.md (see run/compare_run.hpp), and with --plots the
// figures of scripts/plot_compare.py. gridsph compare --resume OUT continues an interrupted one.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "case/input_error.hpp"
#include "commands.hpp"
#include "parallel.hpp"
#include "scripts_dir.hpp"
#include "option_checks.hpp"
#include "run/compare_run.hpp"
#include "run/output_schedule.hpp"
#include "run/run_loop.hpp"

namespace fs = std::filesystem;

namespace gridsph::app {

namespace {
struct CompareArgs {
  std::string case_path, out_dir, reference, validation, resume;
  std::optional<double> plot_time, precision_dt, window;
  CommonRunOptions common;
  std::vector<std::string> modes{"double", "grid", "single"};
  std::vector<std::string> sets;
  std::optional<int> repeat, ensemble;
  std::optional<long long> precision_steps;
  std::optional<std::string> floor_perturbation;
  bool plots = true, overwrite = false, quiet = false, no_floor = false, skip_refused = false;
};

// --plot-time against the frames the runs will write: none at all is an error (found before
// hours of running, not after); a time between frames gets a note naming the nearest.
void check_plot_time(const CaseConfig& cfg, double t) {
  if (t > cfg.time.t_end * (1 + 1e-12))
    bad_option("--plot-time", option_text(t), fmt::format("is after t_end = {} s", cfg.time.t_end));
  if (cfg.time.frame_every <= 0)
    bad_option("--plot-time", option_text(t),
               "no particle frames will be written (time.frame_every = 0); set --set time.frame_every=N so that a "
               "frame falls on that time (frames every N-th output time)");
  const OutputSchedule sched(cfg.time);
  double best = -1;
  for (long long k = 0; k < sched.count(); ++k)
    if (sched.is_frame(k) && (best < 0 || std::abs(sched.time(k) - t) < std::abs(best - t))) best = sched.time(k);
  if (best >= 0 && std::abs(best - t) > 1e-9 * std::max(1.0, t))
    fmt::print(stderr, "gridsph compare: note: no frame at --plot-time {} s; fig7 will show the nearest, t = {} s\n",
               t, best);
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  auto* cmd = app.add_subcommand(
      "compare", "Run a case in several precision modes and compare them with double (Table 2 of the paper)");
  cmd->add_option("case", args->case_path, "Case file (TOML); omitted: the built-in 2D dam break");
  cmd->add_option("--modes,-m", args->modes, "Comma-separated modes (double is always run first, as the reference)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--backend,-b", args->common.backend, "cpu | cuda (overrides run.backend)");
  cmd->add_option("--threads,-j", args->common.threads, "OpenMP threads (overrides run.threads; 0: all)");
  cmd->add_option("--t-end", args->common.t_end, "End time in seconds (overrides time.t_end)");
  auto* out_opt = cmd->add_option("--out,-o", args->out_dir, "Output folder (default: runs/compare_<case name>)");
  cmd->add_option("--repeat,-r", args->repeat, "Runs per mode, alternating modes; elapsed time is the median (default 1)");
  cmd->add_option("--set", args->sets, "Override a case key, e.g. --set resolution.dx=0.001 (repeatable)");
  cmd->add_option("--reference", args->reference,
                  "Compare against the gauges.csv of this run folder instead of this comparison's double run "
                  "(e.g. the untranslated double run of an origin sweep)");
  auto* plots_flag = cmd->add_flag("--plots,!--no-plots", args->plots,
                                   "Make the figures with scripts/plot_compare.py (/usr/bin/python3; the default)");
  cmd->add_option("--validation", args->validation, "Folder of the Martin & Moyce CSVs for the plots");
  cmd->add_option("--plot-time", args->plot_time,
                  "Time of the particle-distribution figure, fig7 (default: last frame; e.g. 90 for a 100 s run, "
                  "with time.frame_every set so that a frame falls on it)");
  cmd->add_flag("--no-floor", args->no_floor, "No perturbed double runs (no chaos floor, no ensemble band)");
  cmd->add_option("--ensemble", args->ensemble,
                  "Perturbed double runs K (default 1: the floor run); their spread is the band of fig5");
  cmd->add_option("--floor-perturbation", args->floor_perturbation,
                  "ulp (default: every fluid position moved by one ulp) | shift (the case translated by k * 1e-9 m) "
                  "| none (an unperturbed second double run: the floor must be 0)");
  cmd->add_option("--precision-steps", args->precision_steps,
                  "Fixed steps of the precision error before chaos (default 400; 0: none)");
  cmd->add_option("--precision-dt", args->precision_dt,
                  "Fixed dt of the precision error [s] (default: time.dt, else 0.9 x double's stable step at t = 0)");
  cmd->add_option("--window", args->window,
                  "Width of the time windows of the floor [s] (default: 1, 2 or 5 x 10^k, about t_end/10)");
  cmd->add_flag("--skip-refused", args->skip_refused,
                "A mode that cannot represent the case (far from the origin) becomes a row 'refused' instead of an "
                "error (origin sweeps)");
  auto* resume_opt = cmd->add_option("--resume", args->resume,
                                     "Continue the interrupted comparison in this folder (its settings and case come "
                                     "from compare.json and case.toml there)");
  cmd->add_flag("--overwrite", args->overwrite, "Replace an existing compare folder");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress lines");
  cmd->callback([args, plots_flag, out_opt, resume_opt, cmd] {
    refuse_under_mpirun("compare");
    if (args->plot_time && !(std::isfinite(*args->plot_time) && *args->plot_time >= 0))
      bad_option("--plot-time", option_text(*args->plot_time), "must be a finite time >= 0");
    CaseConfig cfg;
    CompareOptions opt;
    if (resume_opt->count()) {
      if (args->resume.empty()) bad_option("--resume", "\"\"", "must name a compare folder");
      for (const char* name : {"case", "--modes", "--backend", "--threads", "--t-end", "--out", "--repeat", "--set",
                               "--reference", "--no-floor", "--ensemble", "--floor-perturbation",
                               "--precision-steps", "--precision-dt", "--window", "--skip-refused", "--overwrite"})
        if (cmd->get_option(name)->count())
          bad_option(name, "", fmt::format("cannot be combined with --resume (the comparison's case and settings "
                                           "come from {}/compare.json and case.toml)", args->resume));
      opt = load_compare_for_resume(args->resume, &cfg);
      if (plots_flag->count()) opt.plots = args->plots;
      if (args->plot_time) opt.plot_time = args->plot_time;
      if (!args->validation.empty()) opt.validation = args->validation;
    } else {
      args->common.check();
      for (const auto& m : args->modes) check_mode("--modes", m);
      if (args->modes.empty()) bad_option("--modes", "\"\"", "must name at least one mode");
      check_at_least("--repeat", args->repeat, 1);
      check_at_least("--ensemble", args->ensemble, 1, " (perturbed double runs; --no-floor for none)");
      if (args->ensemble && *args->ensemble > 1000)
        bad_option("--ensemble", option_text((long long)*args->ensemble), "must be at most 1000");
      if (args->no_floor && args->ensemble)
        bad_option("--ensemble", option_text((long long)*args->ensemble), "cannot be combined with --no-floor");
      if (args->no_floor && args->floor_perturbation)
        bad_option("--floor-perturbation", *args->floor_perturbation, "cannot be combined with --no-floor");
      check_at_least("--precision-steps", args->precision_steps, 0, " (0: no precision error)");
      if (args->precision_steps && *args->precision_steps > 10000000)
        bad_option("--precision-steps", option_text(*args->precision_steps), "must be at most 10000000");
      check_positive("--precision-dt", args->precision_dt);
      check_positive("--window", args->window);
      if (out_opt->count() && args->out_dir.empty()) bad_option("--out", "\"\"", "must name a folder");
      std::vector<std::string> sets = args->sets;
      args->common.add_sets(sets);
      cfg = load_case(args->case_path, sets);
      if (!args->reference.empty() && !fs::exists(fs::path(args->reference) / "gauges.csv"))
        throw InputError(args->reference, 0, "--reference", args->reference, "the folder holds no gauges.csv");
      opt.modes = args->modes;
      opt.out_dir = args->out_dir.empty() ? "runs/compare_" + cfg.name : args->out_dir;
      opt.repeat = args->repeat.value_or(1);
      opt.overwrite = args->overwrite;
      opt.reference_dir = args->reference;
      opt.floor = !args->no_floor;
      if (args->floor_perturbation) opt.floor_perturbation = parse_perturbation(*args->floor_perturbation);
      opt.ensemble = args->ensemble.value_or(1);
      opt.precision_steps = args->precision_steps.value_or(400);
      opt.precision_dt = args->precision_dt.value_or(0.0);
      opt.window = args->window.value_or(0.0);
      opt.skip_refused = args->skip_refused;
      opt.plots = args->plots;
      opt.plot_time = args->plot_time;
      opt.validation = args->validation;
    }
    if (opt.plots && opt.plot_time) check_plot_time(cfg, *opt.plot_time);
    if (!args->quiet) opt.log = [](const std::string& s) { fmt::print(stderr, "{}\n", s); };
    install_interrupt_handlers();
    const CompareResult r = run_compare(cfg, opt);
    g_exit_code = r.exit_code;

    if (!args->quiet) {
      fmt::print(stderr, "{:<8} {:>10} {:>8} {:>12} {:>12} {:>12} {:>12}  {}\n", "mode", "elapsed_s", "ratio", "mse",
                 "mse_pre_imp", "max_abs_dev", "mse_H", "status");
      for (const auto& m : r.rows)
        fmt::print(stderr, "{:<8} {:>10.3f} {:>8.3f} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e}  {}\n", m.mode, m.elapsed_s,
                   m.ratio_to_double, m.dev.mse, m.dev.mse_pre_impact, m.dev.max_abs_dev, m.dev.mse_H, m.status);
      if (r.has_floor)
        fmt::print(stderr, "{:<8} {:>10.3f} {:>8.3f} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e}  {} (mean of {})\n",
                   "floor", r.floor.elapsed_s, r.floor.ratio_to_double, r.floor.dev.mse, r.floor.dev.mse_pre_impact,
                   r.floor.dev.max_abs_dev, r.floor.dev.mse_H, r.floor.status, r.members.size());
      fmt::print(stderr, "gridsph compare: wrote {0}/compare.csv and {0}/report.md\n", opt.out_dir);
    }
    if (r.exit_code == kExitInterrupted)
      fmt::print(stderr, "gridsph compare: interrupted; continue with: gridsph compare --resume {}\n", opt.out_dir);
    if (r.exit_code == kExitInterrupted || !opt.plots) return;
    const bool explicit_plots = plots_flag->count() > 0 && opt.plots;

    std::vector<std::string> tried;
    const std::string script = find_script("plot_compare.py", tried);
    if (script.empty()) {
      std::string where;
      for (const auto& t : tried) where += "\n  " + t;
      fmt::print(stderr, "gridsph compare: no figures: scripts/plot_compare.py not found; looked for:{}\n"
                         "  (set GRIDSPH_SCRIPTS_DIR, or run from the source tree)\n", where);
      // Asked for explicitly, a missing script is a failure; by default only a warning.
      if (explicit_plots && g_exit_code == 0) g_exit_code = 1;
      return;
    }
    std::string command = "/usr/bin/python3 " + shell_quote(script) + " " + shell_quote(opt.out_dir);
    if (!opt.validation.empty()) command += " --validation " + shell_quote(opt.validation);
    if (opt.plot_time) command += " --time " + shell_quote(fmt::format("{}", *opt.plot_time));
    if (!args->quiet) fmt::print(stderr, "gridsph compare: {}\n", command);
    const int rc = std::system(command.c_str());
    if (rc != 0) {
      fmt::print(stderr, "gridsph compare: the plot script failed (status {})\n", rc);
      if (g_exit_code == 0) g_exit_code = 1;
    }
  });
}

}  // namespace gridsph::app
