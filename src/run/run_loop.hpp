#pragma once
// One simulation run from a validated case to its output folder: the time loop of Fig. 1, exact
// output times, frames, gauges, progress, interruption, checkpoints and run.json.
#include <atomic>
#include <string>

#include "model/case_config.hpp"

namespace gridsph {

class RunObserver;
class RunGroup;

struct RunOptions {
  std::string out_dir = "out";  // empty: nothing is written (the Python module's out=None)
  bool overwrite = false;
  bool quiet = false;
  bool resume = false;         // continue from out_dir/checkpoint.bin (or resume_from)
  std::string resume_from;     // the checkpoint to resume from, where it is not out_dir's
  long long max_steps = -1;    // stop after this many steps as if interrupted (tests, batch limits)
  bool progress_tty = true;    // a live line when stderr is a terminal
  const std::atomic<int>* interrupt = nullptr;  // > 0: stop as interrupted (run_case: SIGINT/SIGTERM)
  bool keep_measure_rows = false;  // measures' rows also kept in memory (RunSession::measures(): Python)
  RunObserver* observer = nullptr;  // gridsph run --view (model/run_observer.hpp): sees snapshots, may pause or stop the run
};

// Exit codes: 0 completed, 2 bad input (thrown as InputError before anything runs),
// 3 simulation failure (instability, particle lost), 130 interrupted.
constexpr int kExitCompleted = 0;
constexpr int kExitFailed = 3;
constexpr int kExitInterrupted = 130;

struct RunResult {
  int exit_code = 0;
  std::string status;          // completed | interrupted | failed
  std::string message;
  std::string backend, precision;
  int threads = 0;
  size_t fluid = 0, boundary = 0;  // at the end of the run
  size_t fluid_initial = 0;
  long long particles_lost = 0;     // fluid particles removed (lost_particles.csv)
  long long steps = 0;
  double t = 0;
  double wall_loop_s = 0;      // the simulation loop (the paper's "elapsed time")
  double wall_total_s = 0;
  double particle_steps_per_s = 0;
  size_t particles() const { return fluid + boundary; }
};

RunResult run_case(const CaseConfig& cfg, const RunOptions& opt);
// The same run by the processes of `group` (a decomposed run under mpirun: src/mpi), each with
// its block of the domain; the root writes the files, every process its piece of each frame.
RunResult run_case(const CaseConfig& cfg, const RunOptions& opt, RunGroup& group);

// Installs SIGINT/SIGTERM handlers that ask the running loop to stop after the current step.
void install_interrupt_handlers();

}  // namespace gridsph
