#pragma once
// The time loop of Fig. 1 from a state until t_end, an interruption or a failure, one pass at a
// time: the program runs the passes back to back (run_case), the Python module a few at a time
// between its own checks (python/). Every process of a decomposed run runs it in step: the time
// step is reduced over them, and each decision to stop is taken together.
#include <chrono>
#include <memory>
#include <string>

#include "model/case_config.hpp"
#include "model/run_group.hpp"
#include "model/snapshot.hpp"
#include "model/solver.hpp"
#include "run/checkpoint_file.hpp"
#include "run/output_schedule.hpp"
#include "run/progress.hpp"
#include "run/run_loop.hpp"
#include "run/run_measures.hpp"
#include "run/run_outputs.hpp"

namespace gridsph {

class DeviceFramesOffer;

class TimeLoop {
 public:
  TimeLoop(const CaseConfig& cfg, const RunOptions& opt, Solver& solver, RunOutputs& out, RunMeasures& measures,
           LoopState& ls, size_t n_fluid_initial, RunGroup& group);
  ~TimeLoop();
  TimeLoop(const TimeLoop&) = delete;
  TimeLoop& operator=(const TimeLoop&) = delete;

  // One pass: the checkpoints due, the stop check, begin_step, the measures and outputs of t_n,
  // then (unless that was the last output) end_step to t_n+1. Returns false once the run has
  // ended (completed, interrupted or failed: result() says which); it then does nothing more.
  bool advance();
  bool ended() const { return ended_; }
  // The run's result so far (status empty while it goes on), with its steps, time and rates.
  RunResult result();
  // Stop before the next pass as an interrupt does (checkpoint, last frame, exit 130).
  void request_stop() { stop_ = true; }
  // A checkpoint of the state between two passes (the one a resumed run continues from).
  void checkpoint_to(const std::string& path);
  // Rows of the measures written to their files now (the root's).
  void flush_measures();

 private:
  using Clock = std::chrono::steady_clock;
  bool pass();
  void fail(const std::string& why);
  bool stop_requested();
  void interrupt();
  void account_lost();
  bool output(bool frame, const std::string& frame_name, bool gauges);
  void checkpoint();
  void observe(bool force, bool snap_is_current);

  const CaseConfig& cfg_;
  const RunOptions& opt_;
  Solver& solver_;
  RunOutputs& out_;
  RunMeasures& measures_;
  LoopState& ls_;
  const OutputSchedule sched_;
  const std::string checkpoint_;
  const size_t n_fluid_initial_;
  RunGroup& group_;
  Snapshot snap_, view_snap_;

  RunResult res_;
  const long long step0_;
  double particle_steps_ = 0;
  Progress progress_;
  double next_checkpoint_ = 0;
  const Clock::time_point t_loop_;
  double dt_first_ = 0;
  bool ended_ = false, stop_ = false;
  std::unique_ptr<DeviceFramesOffer> offer_;  // withdrawn before the solver goes
};

}  // namespace gridsph
