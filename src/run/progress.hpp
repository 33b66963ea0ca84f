#pragma once
// Progress report on stderr: one live line (simulated time, % done, steps/s, particle-steps/s,
// ETA) redrawn at most 4 times a second on a terminal; a plain line every 10 s otherwise;
// nothing when quiet. The % done is of the whole run; the ETA comes from this process's own pace
// (simulated seconds since t_start per wall second), so that a resumed run does not count the
// simulated time done before it as done in its own elapsed time.
#include <chrono>

namespace gridsph {

// Seconds left: `elapsed` wall seconds took the run from t_start to t; the rest, to t_end, at
// the same pace. 0 at or past t_end; -1 (unknown) before any simulated time has passed.
double eta_seconds(double elapsed, double t, double t_start, double t_end);

class Progress {
 public:
  Progress(bool quiet, bool tty, double t_start, double t_end);
  void update(double t, long long steps, double particles, long long lost = 0);
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  bool quiet_, tty_;
  double t_start_, t_end_;
  Clock::time_point start_, last_;
  bool drawn_ = false;
};

}  // namespace gridsph
