#pragma once
// Progress report on stderr: one live line (simulated time, % done, steps/s, particle-steps/s,
// ETA) redrawn at most 4 times a second on a terminal; a plain line every 10 s otherwise;
// nothing when quiet.
#include <chrono>

namespace gridsph {

class Progress {
 public:
  Progress(bool quiet, bool tty, double t_end);
  void update(double t, long long steps, double particles, long long lost = 0);
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  bool quiet_, tty_;
  double t_end_;
  Clock::time_point start_, last_;
  double t_first_ = -1;
  bool drawn_ = false;
};

}  // namespace gridsph
