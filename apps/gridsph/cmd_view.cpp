// gridsph view RUN_DIR: replay a run's frames in a window, or render one to PNG (--screenshot).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>

#include "case/input_error.hpp"
#include "commands.hpp"
#include "parallel.hpp"
#ifdef GRIDSPH_HAVE_VIEW
#include "view/replay.hpp"
#include "view/view_error.hpp"
#endif

namespace gridsph::app {

namespace {
struct ViewArgs {
  std::string dir, screenshot, color = "speed", size = "1024x768", mode;
  double time = NAN;
  int bench_frames = 0;
};
}  // namespace

void add_view_command(CLI::App& app) {
  auto args = std::make_shared<ViewArgs>();
  auto* cmd = app.add_subcommand(
      "view", "Replay a run's frames in a window (time slider, play/pause, step, speed), or render one to PNG");
  cmd->add_option("run_dir", args->dir, "A run folder (frames.pvd; a run still going shows what is there) or a compare folder")
      ->required();
  cmd->add_option("--screenshot", args->screenshot,
                  "Render into this PNG and exit, with no window: through EGL when there is no display "
                  "(DISPLAY and WAYLAND_DISPLAY unset, or GRIDSPH_VIEW_HEADLESS=1)");
  cmd->add_option("--time,-t", args->time, "Show the frame nearest this simulated time [s] (default: the first; "
                                           "with --screenshot: the last)");
  cmd->add_option("--color,-c", args->color, "speed | pressure | density | distance (compare folders: to double)");
  cmd->add_option("--size", args->size, "Picture size WxH in pixels (default 1024x768)");
  cmd->add_option("--mode", args->mode, "Compare folders: the mode to show (default: grid, gridf, single, double)");
  cmd->add_option("--bench-frames", args->bench_frames,
                  "With --screenshot: also time N pictures of that frame and print the frames per second");
  cmd->callback([args] {
    refuse_under_mpirun("view");
    int w = 0, h = 0;
    char x = 0;
    if (std::sscanf(args->size.c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X'))
      throw InputError("--size", 0, "--size", args->size, "expected WxH, e.g. 1024x768");
#ifdef GRIDSPH_HAVE_VIEW
    view::ReplayOptions o;
    o.dir = args->dir;
    o.mode = args->mode;
    o.screenshot = args->screenshot;
    o.time = args->time;
    o.color = args->color;
    o.width = w;
    o.height = h;
    o.bench_frames = args->bench_frames;
    try {
      g_exit_code = view::run_replay(o);
    } catch (const view::ViewUnavailable& e) {
      throw InputError("gridsph view", 0, "", "", std::string(args->screenshot.empty() ? "cannot open a window: " : "cannot draw the picture: ") + e.what());
    }
#else
    throw InputError("gridsph view", 0, "", "", kNoViewMessage);
#endif
  });
}

}  // namespace gridsph::app
