#pragma once
// gridsph view RUN_DIR: the replay of a run's frames (frames.pvd) in a window, with a time
// slider, play/pause, step and speed; or, with a screenshot path, one picture rendered without
// a window on show (an invisible window under the display there is) and written as PNG.
#include <cmath>
#include <string>

namespace gridsph::view {

struct ReplayOptions {
  std::string dir;
  std::string mode;           // compare folders: which mode (empty: grid, gridf, single, double)
  std::string screenshot;     // non-empty: write this PNG and exit
  double time = NAN;          // the frame nearest this time (NaN: the last frame)
  std::string color = "speed";
  int width = 1024, height = 768;
  int bench_frames = 0;       // > 0: also time this many pictures (upload and draw, draw only)
};

// Returns the exit code. Throws InputError for a bad folder or option, ViewUnavailable when no
// window can be opened.
int run_replay(const ReplayOptions& opt);

}  // namespace gridsph::view
