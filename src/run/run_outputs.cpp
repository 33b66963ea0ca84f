#include "run/run_outputs.hpp"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>

#include "case/input_error.hpp"
#include "run/run_measures.hpp"

namespace fs = std::filesystem;

namespace gridsph {
namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

RunOutputs::RunOutputs(const fs::path& dir, const CaseConfig& cfg, const SolverSetup& setup, RunGroup& group)
    : dir_(dir),
      cfg_(cfg),
      group_(group),
      ctx_(make_gauge_context(cfg, setup)),
      gauge_query_(gauge_query(cfg.gauges, ctx_)),
      columns_(gridsph::gauge_columns(cfg.gauges, cfg.dim)),
      pvd_((dir / "frames.pvd").string()),
      series_((dir / "frames.hdf.series").string()),
      hdf5_{cfg.output.fields, cfg.output.position, cfg.output.compression} {
  if (cfg.output.format != "hdf5" || !writes()) return;
  if (!hdf5_frames_available())
    throw InputError(cfg.source, 0, "output.format", "\"hdf5\"",
                     "this build has no HDF5: install libhdf5-openmpi-dev and rebuild, or write vtp frames");
  if (group.size() > 1 && !hdf5_frames_parallel())
    throw InputError(cfg.source, 0, "output.format", "\"hdf5\"",
                     "this build's HDF5 is serial, so the processes cannot write one file together: build "
                     "with libhdf5-openmpi-dev, or write vtp frames");
}

void RunOutputs::start_new() {
  if (!group_.root() || !writes()) return;
  gauges_.open((dir_ / "gauges.csv").string(), columns_);
  lost_.open((dir_ / "lost_particles.csv").string(), lost_columns());
}

void RunOutputs::continue_after(double last_out, long long step) {
  if (!group_.root() || !writes()) return;
  gauges_.open_append((dir_ / "gauges.csv").string(), columns_, last_out);
  lost_.open_append((dir_ / "lost_particles.csv").string(), lost_columns(), double(step) - 0.5);
  if (fs::exists(pvd_.path())) {
    pvd_ = PvdWriter::load(pvd_.path());
    pvd_.truncate_after(last_out);
  }
  series_.load_until(last_out);
}

void RunOutputs::frame(const Snapshot& snap, const std::string& name) {
  if (!writes()) return;
  const auto t0 = Clock::now();
  if (cfg_.output.format == "hdf5") {  // one file, written by every process together
    write_vtkhdf((dir_ / "frames" / (name + ".hdf")).string(), snap, hdf5_, group_.mpi_comm());
    if (group_.root()) {
      series_.add(snap.t, "frames/" + name + ".hdf");
      series_.write();
    }
  } else if (group_.size() == 1) {
    write_vtp((dir_ / "frames" / (name + ".vtp")).string(), snap);
    pvd_.add(snap.t, "frames/" + name + ".vtp");
    pvd_.write();
  } else {
    write_vtp((dir_ / "frames" / piece(name, group_.rank())).string(), snap);
    group_.barrier();  // every piece is there before the index names it
    if (group_.root()) {
      std::vector<std::string> pieces;
      for (int r = 0; r < group_.size(); ++r) pieces.push_back(piece(name, r));
      write_pvtp((dir_ / "frames" / (name + ".pvtp")).string(), pieces);
      pvd_.add(snap.t, "frames/" + name + ".pvtp");
      pvd_.write();
    }
  }
  seconds_ += since(t0);
}

void RunOutputs::gauges(Solver& solver, double t) {
  const auto t0 = Clock::now();
  solver.measure(gauge_query_, gauge_sums_);
  reduce_sums(group_, gauge_sums_);
  if (group_.root()) {
    gauge_rows_.push_back(gauge_row(t, gauge_sums_, cfg_.gauges, ctx_));
    if (gauges_.is_open()) gauges_.row(gauge_rows_.back());
  }
  seconds_ += since(t0);
}

void RunOutputs::lost(long long step, double t, std::vector<LostParticle> all) {
  if (!lost_.is_open()) return;
  std::sort(all.begin(), all.end(), [](const LostParticle& a, const LostParticle& b) { return a.id < b.id; });
  for (const auto& p : all)
    lost_.row({double(step), t, double(p.id), double(p.reason), p.pos[0], p.pos[1], p.pos[2], p.vel[0], p.vel[1],
               p.vel[2], p.rho});
}

std::string RunOutputs::piece(const std::string& name, int rank) { return fmt::format("{}_p{:04d}.vtp", name, rank); }

}  // namespace gridsph
