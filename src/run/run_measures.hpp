#pragma once
// The case's measures during a run: which are due at a step, the solver's sums for them (reduced
// over the processes of a decomposed run), and their rows in measure/NAME.csv, kept in memory and
// written in blocks (at every output time, checkpoint and the run's end). A resumed run keeps the
// rows from before its checkpoint and takes the measures again from there, as the uninterrupted
// run took them.
#include <filesystem>
#include <string>
#include <vector>

#include "io/csv_writer.hpp"
#include "measure/measures.hpp"
#include "model/case_config.hpp"
#include "model/run_group.hpp"
#include "model/solver.hpp"
#include "model/solver_setup.hpp"

namespace gridsph {

// The sums of one query, combined over the processes of a decomposed run (exactly: see
// model/measure_query.hpp); nothing to do in a single process.
void reduce_sums(RunGroup& group, MeasureSums& s);

class RunMeasures {
 public:
  RunMeasures(const std::filesystem::path& run_dir, const CaseConfig& cfg, const SolverSetup& whole, RunGroup& group);

  bool empty() const { return ms_.empty(); }
  void start_new();
  // A run without an output folder (the Python module's out=None): no files; a resumed one
  // decides from its checkpoint's t and dt_prev which measures are due next.
  void start_without_files(double t, double dt_prev);
  // Keep every row in memory as well (read while the run goes on: the Python module).
  void keep_rows() { keep_ = true; }
  size_t size() const { return ms_.size(); }
  const std::string& name(size_t k) const { return ms_[k].common.name; }
  const std::vector<std::string>& columns(size_t k) const { return ms_[k].columns; }
  const std::vector<std::vector<double>>& rows(size_t k) const { return kept_[k]; }
  // A resumed run: t and dt_prev of the checkpoint (the rows of its step and later are taken again).
  void continue_after(double t, double dt_prev);
  // Called by every process after begin_step at every step: takes the measures due at (t, step).
  void step(Solver& solver, double t, long long step);
  // The buffered rows to their files (the root's).
  void flush();
  double seconds() const { return seconds_; }

 private:
  bool due(size_t k, double t, long long step) const;
  long long interval(size_t k, double t) const;
  void reduce(MeasureSums& s);

  std::filesystem::path dir_;
  RunGroup& group_;
  std::vector<CompiledMeasure> ms_;
  std::vector<long long> last_interval_;  // per measure with `every` in seconds: the interval of its last row
  std::vector<CsvWriter> files_;
  std::vector<std::vector<std::vector<double>>> pending_, kept_;
  bool keep_ = false;
  std::vector<size_t> due_;
  MeasureSums sums_, fine_sums_;
  size_t pending_rows_ = 0;
  double seconds_ = 0;
};

}  // namespace gridsph
