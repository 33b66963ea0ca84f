// gridsph compare [CASE.toml] [options]: the case in several precision modes, double first as
// the reference; elapsed times and deviations of the surge front -> OUT/compare.csv, report.md
// (see run/compare_run.hpp), and with --plots the figures of scripts/plot_compare.py.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "case/input_error.hpp"
#include "commands.hpp"
#include "option_checks.hpp"
#include "run/compare_run.hpp"
#include "run/run_loop.hpp"

namespace fs = std::filesystem;

namespace gridsph::app {

namespace {
struct CompareArgs {
  std::string case_path, out_dir, reference, validation;
  std::optional<double> plot_time;
  CommonRunOptions common;
  std::vector<std::string> modes{"double", "grid", "single"};
  std::vector<std::string> sets;
  std::optional<int> repeat;
  bool plots = true, overwrite = false, quiet = false;
};

std::string shell_quote(const std::string& s) {
  std::string r = "'";
  for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return r + "'";
}

// scripts/plot_compare.py: $GRIDSPH_SCRIPTS_DIR, ./scripts, then next to the executable
// (<exe>/../../scripts for a build folder inside the source tree, <exe dir>/../share/gridsph/scripts
// for an installed program), then $GRIDSPH_SOURCE_DIR/scripts. Empty if none exists.
std::string find_plot_script(std::vector<std::string>& tried) {
  std::vector<fs::path> dirs;
  if (const char* e = std::getenv("GRIDSPH_SCRIPTS_DIR")) dirs.emplace_back(e);
  dirs.push_back(fs::current_path() / "scripts");
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back(exe / ".." / ".." / "scripts");
    dirs.push_back(exe.parent_path() / ".." / "share" / "gridsph" / "scripts");
  }
  if (const char* e = std::getenv("GRIDSPH_SOURCE_DIR")) dirs.push_back(fs::path(e) / "scripts");
  for (const auto& d : dirs) {
    const fs::path p = (d / "plot_compare.py").lexically_normal();
    tried.push_back(p.string());
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  return {};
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
  cmd->add_option("--plot-time", args->plot_time, "Time of the particle-distribution figure (default: last frame)");
  cmd->add_flag("--overwrite", args->overwrite, "Replace an existing compare folder");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress lines");
  cmd->callback([args, plots_flag, out_opt] {
    args->common.check();
    for (const auto& m : args->modes) check_mode("--modes", m);
    if (args->modes.empty()) bad_option("--modes", "\"\"", "must name at least one mode");
    check_at_least("--repeat", args->repeat, 1);
    if (args->plot_time && !(std::isfinite(*args->plot_time) && *args->plot_time >= 0))
      bad_option("--plot-time", option_text(*args->plot_time), "must be a finite time >= 0");
    if (out_opt->count() && args->out_dir.empty()) bad_option("--out", "\"\"", "must name a folder");
    std::vector<std::string> sets = args->sets;
    args->common.add_sets(sets);
    const CaseConfig cfg = load_case(args->case_path, sets);
    if (!args->reference.empty() && !fs::exists(fs::path(args->reference) / "gauges.csv"))
      throw InputError(args->reference, 0, "--reference", args->reference, "the folder holds no gauges.csv");

    CompareOptions opt;
    opt.modes = args->modes;
    opt.out_dir = args->out_dir.empty() ? "runs/compare_" + cfg.name : args->out_dir;
    opt.repeat = args->repeat.value_or(1);
    opt.overwrite = args->overwrite;
    opt.reference_dir = args->reference;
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
      fmt::print(stderr, "gridsph compare: wrote {0}/compare.csv and {0}/report.md\n", opt.out_dir);
    }
    if (r.exit_code == kExitInterrupted || !args->plots) return;
    const bool explicit_plots = plots_flag->count() > 0 && args->plots;

    std::vector<std::string> tried;
    const std::string script = find_plot_script(tried);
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
    if (!args->validation.empty()) command += " --validation " + shell_quote(args->validation);
    if (args->plot_time) command += " --time " + shell_quote(fmt::format("{}", *args->plot_time));
    if (!args->quiet) fmt::print(stderr, "gridsph compare: {}\n", command);
    const int rc = std::system(command.c_str());
    if (rc != 0) {
      fmt::print(stderr, "gridsph compare: the plot script failed (status {})\n", rc);
      if (g_exit_code == 0) g_exit_code = 1;
    }
  });
}

}  // namespace gridsph::app
