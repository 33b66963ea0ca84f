#include "run/progress.hpp"

#include <cstdio>
#include <fmt/format.h>

namespace gridsph {

namespace {
std::string clock_text(double s) {
  if (!(s >= 0) || s > 1e7) return "--:--";
  const long long v = (long long)(s + 0.5);
  return v >= 3600 ? fmt::format("{}:{:02d}:{:02d}", v / 3600, (v / 60) % 60, v % 60)
                   : fmt::format("{}:{:02d}", v / 60, v % 60);
}
}  // namespace

double eta_seconds(double elapsed, double t, double t_start, double t_end) {
  if (t >= t_end) return 0;
  const double done = t - t_start;  // simulated seconds this process has covered
  return done > 0 ? elapsed * (t_end - t) / done : -1;
}

Progress::Progress(bool quiet, bool tty, double t_start, double t_end)
    : quiet_(quiet), tty_(tty), t_start_(t_start), t_end_(t_end), start_(Clock::now()), last_(start_) {}

void Progress::update(double t, long long steps, double particles, long long lost) {
  if (quiet_) return;
  const auto now = Clock::now();
  const double since_last = std::chrono::duration<double>(now - last_).count();
  if (since_last < (tty_ ? 0.25 : 10.0)) return;
  last_ = now;
  const double el = std::chrono::duration<double>(now - start_).count();
  const double frac = t_end_ > 0 ? t / t_end_ : 0;
  const double sps = el > 0 ? double(steps) / el : 0;
  const double eta = eta_seconds(el, t, t_start_, t_end_);
  std::string line = fmt::format("t = {:.4f} s  {:5.1f}%  {:.0f} steps/s  {:.3g} particle-steps/s  ETA {}", t,
                                 100 * frac, sps, sps * particles, clock_text(eta));
  if (lost > 0) line += fmt::format("  lost {}", lost);
  if (tty_) {
    fmt::print(stderr, "\r{:<90}", line);
    drawn_ = true;
  } else {
    fmt::print(stderr, "gridsph: {}\n", line);
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (drawn_) fmt::print(stderr, "\n");
}

}  // namespace gridsph
