#pragma once
// The files a run writes while it goes: gauges.csv, lost_particles.csv, the frames and
// frames.pvd (the root writes them; in a decomposed run every process writes its piece of each
// frame and the root the .pvtp that lists them). On a resumed run they continue where the
// checkpoint left off (later rows and frames are dropped). A run without an output folder (the
// Python module's out=None) writes none of them and keeps only the gauges' rows in memory.
#include <filesystem>
#include <string>
#include <vector>

#include "io/csv_writer.hpp"
#include "io/vtk_writer.hpp"
#include "io/vtkhdf_writer.hpp"
#include "measure/gauges.hpp"
#include "model/case_config.hpp"
#include "model/run_group.hpp"
#include "model/snapshot.hpp"
#include "model/solver.hpp"
#include "model/solver_setup.hpp"

namespace gridsph {

class RunOutputs {
 public:
  // dir empty: nothing is written (frames are skipped, gauges kept in memory only).
  RunOutputs(const std::filesystem::path& dir, const CaseConfig& cfg, const SolverSetup& setup, RunGroup& group);

  bool writes() const { return !dir_.empty(); }
  void start_new();
  // last_out: the last output time written; step: the checkpoint's step (the removals of that
  // step and later are recomputed).
  void continue_after(double last_out, long long step);
  // A frame of the snapshot (already taken) as frames/<name>.vtp, or in a decomposed run as the
  // pieces frames/<name>_p<rank>.vtp listed by frames/<name>.pvtp; with [output] format = "hdf5"
  // as frames/<name>.hdf, listed by frames.hdf.series.
  void frame(const Snapshot& snap, const std::string& name);
  // One row of gauges.csv, measured by the solver on its backend (measure/gauges.hpp): every
  // process's sums combined, written by the root.
  void gauges(Solver& solver, double t);
  // lost_particles.csv: one row per removed particle (positions absolute, as in the frames;
  // reason 1: left the domain, 2: density out of range), in id order within a step.
  static std::vector<std::string> lost_columns() {
    return {"step", "t", "id", "reason", "x", "y", "z", "vx", "vy", "vz", "rho"};
  }
  void lost(long long step, double t, std::vector<LostParticle> all);
  double seconds() const { return seconds_; }
  void add_seconds(double s) { seconds_ += s; }

  // The gauges' columns and the rows this process measured since it started (the root's; a
  // resumed run's from its checkpoint on), for callers that read them while the run goes on.
  const std::vector<std::string>& gauge_columns() const { return columns_; }
  const std::vector<std::vector<double>>& gauge_rows() const { return gauge_rows_; }

 private:
  static std::string piece(const std::string& name, int rank);

  std::filesystem::path dir_;
  const CaseConfig& cfg_;
  RunGroup& group_;
  GaugeContext ctx_;
  MeasureQuery gauge_query_;
  MeasureSums gauge_sums_;
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> gauge_rows_;
  CsvWriter gauges_, lost_;
  PvdWriter pvd_;
  VtkHdfSeries series_;
  VtkHdfOptions hdf5_;
  double seconds_ = 0;
};

}  // namespace gridsph
