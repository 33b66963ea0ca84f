#pragma once
// Time per phase of a step (PhaseTimes). The solver base marks the phase boundaries; how a mark
// becomes seconds is the backend's: the host clock for the CPU, events on the stream for CUDA,
// which are read only when the times are asked for, so the GPU never waits for a mark.
#include <chrono>

#include "model/solver.hpp"

namespace gridsph {

enum class Phase { search, density, forces, integrate };

inline double& phase_slot(PhaseTimes& t, Phase p) {
  switch (p) {
    case Phase::search: return t.search;
    case Phase::density: return t.density;
    case Phase::forces: return t.forces;
    case Phase::integrate: break;
  }
  return t.integrate;
}

class PhaseClock {
 public:
  virtual ~PhaseClock() = default;
  virtual void start() = 0;              // a new run of phases begins now
  virtual void mark(Phase finished) = 0; // the phase that just ended, timed from the last mark
  virtual PhaseTimes totals() = 0;       // everything marked so far
  virtual void reset() = 0;
};

class HostPhaseClock final : public PhaseClock {
  using Clock = std::chrono::steady_clock;

 public:
  void start() override { last_ = Clock::now(); }
  void mark(Phase p) override {
    const auto now = Clock::now();
    phase_slot(t_, p) += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }
  PhaseTimes totals() override { return t_; }
  void reset() override { t_ = PhaseTimes{}; }

 private:
  PhaseTimes t_;
  Clock::time_point last_ = Clock::now();
};

}  // namespace gridsph
