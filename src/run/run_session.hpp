#pragma once
// One simulation run held open between its steps: the output folder prepared (or none), the
// solver built (or restored from a checkpoint), its outputs, measures and time loop. run_case
// drives it to the end at once; the Python module (python/) steps it, reads its state and
// checkpoints it in between.
#include <chrono>
#include <memory>
#include <string>

#include "model/case_config.hpp"
#include "model/run_group.hpp"
#include "model/solver.hpp"
#include "model/solver_setup.hpp"
#include "run/checkpoint_file.hpp"
#include "run/run_loop.hpp"
#include "run/run_measures.hpp"
#include "run/run_outputs.hpp"

namespace gridsph {

class TimeLoop;

class RunSession {
 public:
  // Throws InputError (folder refused, bad checkpoint, a backend's refusal of the case) before
  // anything runs. `group` must outlive the session; without one the run is a single process.
  RunSession(const CaseConfig& cfg, const RunOptions& opt, RunGroup& group);
  RunSession(const CaseConfig& cfg, const RunOptions& opt);
  ~RunSession();
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  // One pass of the time loop (time_loop.hpp); false once the run has ended.
  bool advance();
  bool ended() const;
  // The run's result, run.json (when there is a folder) and the summary line; once, at the end
  // (or wherever the caller stops).
  RunResult finish();
  // The state between two passes as a checkpoint file (as the program's --resume reads it).
  void checkpoint(const std::string& path);

  const CaseConfig& config() const { return cfg_; }
  const RunOptions& options() const { return opt_; }
  const LoopState& state() const { return ls_; }
  Solver& solver() { return *solver_; }
  const SolverSetup& setup() const { return setup_; }
  const RunOutputs& outputs() const { return *out_; }
  const RunMeasures& measures() const { return *measures_; }
  // Rows of the measures to their files now.
  void flush();
  // Initial conditions from a script: before the first pass of a new single-process run, the
  // fluid particles' positions and/or velocities (dim values per particle, in id order, absolute
  // coordinates) replace the case's; the solver, outputs and loop are built again from them.
  // Null leaves that field as it is. New positions take rho0 as initial density (the case's
  // hydrostatic densities belong to its own layout). Throws std::logic_error when too late.
  void set_initial_fluid(const std::vector<double>* pos, const std::vector<double>* vel);
  long long passes() const { return passes_; }

 private:
  using Clock = std::chrono::steady_clock;
  void start();
  void build();
  void prepare_folder();

  const Clock::time_point t_start_;
  const CaseConfig cfg_;
  const RunOptions opt_;
  std::unique_ptr<RunGroup> own_group_;
  RunGroup* group_;
  SolverSetup whole_, setup_;
  std::unique_ptr<Solver> solver_;
  std::unique_ptr<RunOutputs> out_;
  std::unique_ptr<RunMeasures> measures_;
  LoopState ls_;
  long long step0_ = 0;
  std::unique_ptr<TimeLoop> loop_;
  bool finished_ = false;
  long long passes_ = 0;
};

}  // namespace gridsph
