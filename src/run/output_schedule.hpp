#pragma once
// The exact output times of a run: k * output_interval for k = 0, 1, ... below t_end, then t_end
// itself. Computed from k (never accumulated), so every run and every mode of a case uses the
// same instants bit for bit, and the step before each is shortened to land on it.
#include <cmath>

#include "model/case_config.hpp"

namespace gridsph {

class OutputSchedule {
 public:
  explicit OutputSchedule(const TimeSpec& t) : interval_(t.output_interval), t_end_(t.t_end), frame_every_(t.frame_every) {
    const double k = std::floor(t_end_ / interval_ * (1 + 1e-12));
    regular_ = (long long)k + 1;  // 0 .. k
    extra_end_ = time(regular_ - 1) < t_end_ * (1 - 1e-12);
  }
  long long count() const { return regular_ + (extra_end_ ? 1 : 0); }
  double time(long long k) const { return k < regular_ ? double(k) * interval_ : t_end_; }
  bool is_frame(long long k) const {
    return frame_every_ > 0 && (k % frame_every_ == 0 || k == count() - 1);
  }

 private:
  double interval_, t_end_;
  int frame_every_;
  long long regular_ = 1;
  bool extra_end_ = false;
};

}  // namespace gridsph
