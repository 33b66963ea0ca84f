// gridsph run [CASE.toml] [options]: one simulation into an output folder.
#include <fmt/format.h>

#include <filesystem>
#include <thread>

#include "case/case_reader.hpp"
#include "case/input_error.hpp"
#include "commands.hpp"
#include "option_checks.hpp"
#include "parallel.hpp"
#include "run/run_loop.hpp"
#ifdef GRIDSPH_HAVE_VIEW
#include "view/live_view.hpp"
#endif

namespace gridsph::app {

namespace {
struct RunArgs {
  std::string case_path, out_dir, resume_dir;
  CommonRunOptions common;
  bool overwrite = false, quiet = false, view = false;
  std::string view_screenshot;
  std::optional<long long> max_steps;
  std::vector<std::string> sets;
};
}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Run a case (default: the built-in 2D dam break of the paper)");
  cmd->add_option("case", args->case_path, "Case file (TOML); omitted: the built-in 2D dam break");
  cmd->add_option("--precision,-p", args->common.precision,
                  precision_names_text() + " (overrides run.precision)");
  cmd->add_option("--backend,-b", args->common.backend, "cpu | cuda (overrides run.backend)");
  cmd->add_option("--threads,-j", args->common.threads, "OpenMP threads (overrides run.threads; 0: all)");
  auto* out_opt = cmd->add_option("--out,-o", args->out_dir, "Output folder (default: runs/<case name>)");
  cmd->add_option("--t-end", args->common.t_end, "End time in seconds (overrides time.t_end)");
  cmd->add_option("--set", args->sets, "Override a case key, e.g. --set resolution.dx=0.001 (repeatable)");
  cmd->add_flag("--overwrite", args->overwrite, "Replace an existing output folder");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress and no summary line");
  cmd->add_option("--resume", args->resume_dir, "Continue the interrupted run in this folder from its checkpoint");
  cmd->add_option("--max-steps", args->max_steps, "Stop after this many steps as if interrupted (checkpoint written)");
  auto* view = cmd->add_flag("--view", args->view,
                             "Show the particles in a window while the run goes on (same outputs; q/Esc stops "
                             "it as Ctrl-C does); needs a display");
  cmd->add_option("--view-screenshot", args->view_screenshot,
                  "With --view: when the run stops (end, --max-steps, q), save the window's last picture as this PNG")
      ->needs(view);
  cmd->callback([args, out_opt] {
    args->common.check();
    check_at_least("--max-steps", args->max_steps, 0);
    if (out_opt->count() && args->out_dir.empty()) bad_option("--out", "\"\"", "must name a folder");
    std::vector<std::string> sets = args->sets;
    args->common.add_sets(sets);
    RunOptions opt;
    opt.overwrite = args->overwrite;
    opt.quiet = args->quiet;
    opt.max_steps = args->max_steps.value_or(-1);
    CaseConfig cfg;
    if (!args->resume_dir.empty()) {
      if (!args->case_path.empty())
        throw InputError(args->case_path, 0, "--resume", args->resume_dir,
                         "give either a case file or --resume, not both (a resumed run uses the folder's case.toml)");
      opt.resume = true;
      opt.out_dir = args->resume_dir;
      const auto stored = (std::filesystem::path(args->resume_dir) / "case.toml").string();
      if (!std::filesystem::exists(stored))
        throw InputError(args->resume_dir, 0, "--resume", args->resume_dir, "the folder holds no case.toml");
      cfg = read_case_file(stored, sets);
    } else {
      cfg = load_case(args->case_path, sets);
      opt.out_dir = args->out_dir.empty() ? "runs/" + cfg.name : args->out_dir;
    }
#ifdef GRIDSPH_HAVE_VIEW
    // The window opens before anything is written: without a display the run does not start.
    std::unique_ptr<view::LiveView> live;
    if (args->view) {
      double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
      for (int d = 0; d < cfg.dim; ++d) {
        lo[d] = cfg.domain.min[d] + cfg.origin[d];
        hi[d] = cfg.domain.max[d] + cfg.origin[d];
      }
      // A CPU run with a thread on every core leaves the window no spare core.
      const int cores = int(std::thread::hardware_concurrency());
      const bool cores_busy = cfg.run.backend == "cpu" && (cfg.run.threads <= 0 || cfg.run.threads >= cores);
      try {
        live = view::LiveView::open(cfg.dim, lo, hi, fmt::format("gridsph run: {} [{}]", cfg.name, cfg.run.precision),
                                    (std::filesystem::path(opt.out_dir) / "screenshots").string(), cfg.dx,
                                    cores_busy);
      } catch (const view::ViewUnavailable& e) {
        throw InputError("gridsph run", 0, "--view", "", std::string("cannot open a window: ") + e.what());
      }
      opt.observer = live.get();
    }
#else
    if (args->view) throw InputError("gridsph run", 0, "--view", "", kNoViewMessage);
#endif
    install_interrupt_handlers();
    const RunResult r = run_case(cfg, opt, run_group());
    g_exit_code = r.exit_code;
#ifdef GRIDSPH_HAVE_VIEW
    if (live) {
      if (!args->view_screenshot.empty()) live->request_screenshot(args->view_screenshot);
      const view::LiveViewReport rep = live->close();
      if (!rep.error.empty()) fmt::print(stderr, "gridsph: view: the window failed during the run: {}\n", rep.error);
      fmt::print(stderr,
                 "gridsph: view: {} pictures drawn ({:.1f} frames/s; the window could draw {:.1f}/s on {}); {} snapshots, "
                 "the last every {} steps; snapshots took {:.2f} % of the loop's {:.2f} s; frames through the {}{}\n",
                 rep.frames_drawn, rep.fps, rep.draw_fps, rep.renderer, rep.snapshots, rep.k_final,
                 100 * rep.solver_slowdown, rep.loop_s, rep.frames_path,
                 rep.device_frames > 0 ? fmt::format(", {} of them written there", rep.device_frames) : "");
    }
#endif
  });
}

}  // namespace gridsph::app
