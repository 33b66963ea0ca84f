#include "run/run_loop.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <optional>

#include "case/case_reader.hpp"
#include "case/input_error.hpp"
#include "case/particle_builder.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_writer.hpp"
#include "io/vtk_writer.hpp"
#include "io/vtkhdf_writer.hpp"
#include "measure/gauges.hpp"
#include "model/run_group.hpp"
#include "model/run_observer.hpp"
#include "model/solver.hpp"
#include "run/checkpoint_file.hpp"
#include "run/make_solver.hpp"
#include "run/output_folder.hpp"
#include "run/output_schedule.hpp"
#include "run/progress.hpp"
#include "run/run_measures.hpp"
#include "run/run_report.hpp"

namespace fs = std::filesystem;

namespace gridsph {
namespace {

std::atomic<int> g_interrupt{0};

extern "C" void on_signal(int sig) {
  if (g_interrupt.fetch_add(1) > 0) {  // second signal: give up at once
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// LostParticle records as bytes, to be gathered from the processes of a decomposed run.
std::string to_bytes(const std::vector<LostParticle>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(LostParticle));
}
void append_from_bytes(const std::string& b, std::vector<LostParticle>& to) {
  const size_t n = b.size() / sizeof(LostParticle);
  const size_t at = to.size();
  to.resize(at + n);
  std::memcpy(to.data() + at, b.data(), n * sizeof(LostParticle));
}

// The files a run writes while it goes: gauges.csv, lost_particles.csv, the frames and
// frames.pvd (the root writes them; in a decomposed run every process writes its piece of each
// frame and the root the .pvtp that lists them). On a resumed run they continue where the
// checkpoint left off (later rows and frames are dropped).
class RunOutputs {
 public:
  RunOutputs(const fs::path& dir, const CaseConfig& cfg, const SolverSetup& setup, RunGroup& group)
      : dir_(dir),
        cfg_(cfg),
        group_(group),
        ctx_(make_gauge_context(cfg, setup)),
        gauge_query_(gauge_query(cfg.gauges, ctx_)),
        columns_(gauge_columns(cfg.gauges, cfg.dim)),
        pvd_((dir / "frames.pvd").string()),
        series_((dir / "frames.hdf.series").string()),
        hdf5_{cfg.output.fields, cfg.output.position, cfg.output.compression} {
    if (cfg.output.format != "hdf5") return;
    if (!hdf5_frames_available())
      throw InputError(cfg.source, 0, "output.format", "\"hdf5\"",
                       "this build has no HDF5: install libhdf5-openmpi-dev and rebuild, or write vtp frames");
    if (group.size() > 1 && !hdf5_frames_parallel())
      throw InputError(cfg.source, 0, "output.format", "\"hdf5\"",
                       "this build's HDF5 is serial, so the processes cannot write one file together: build "
                       "with libhdf5-openmpi-dev, or write vtp frames");
  }

  void start_new() {
    if (!group_.root()) return;
    gauges_.open((dir_ / "gauges.csv").string(), columns_);
    lost_.open((dir_ / "lost_particles.csv").string(), lost_columns());
  }
  // last_out: the last output time written; step: the checkpoint's step (the removals of that
  // step and later are recomputed).
  void continue_after(double last_out, long long step) {
    if (!group_.root()) return;
    gauges_.open_append((dir_ / "gauges.csv").string(), columns_, last_out);
    lost_.open_append((dir_ / "lost_particles.csv").string(), lost_columns(), double(step) - 0.5);
    if (fs::exists(pvd_.path())) {
      pvd_ = PvdWriter::load(pvd_.path());
      pvd_.truncate_after(last_out);
    }
    series_.load_until(last_out);
  }
  // A frame of the snapshot (already taken) as frames/<name>.vtp, or in a decomposed run as the
  // pieces frames/<name>_p<rank>.vtp listed by frames/<name>.pvtp; with [output] format = "hdf5"
  // as frames/<name>.hdf, listed by frames.hdf.series.
  void frame(const Snapshot& snap, const std::string& name) {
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
  // One row of gauges.csv, measured by the solver on its backend (measure/gauges.hpp): every
  // process's sums combined, written by the root.
  void gauges(Solver& solver, double t) {
    const auto t0 = Clock::now();
    solver.measure(gauge_query_, gauge_sums_);
    reduce_sums(group_, gauge_sums_);
    if (group_.root()) gauges_.row(gauge_row(t, gauge_sums_, cfg_.gauges, ctx_));
    seconds_ += since(t0);
  }
  // lost_particles.csv: one row per removed particle (positions absolute, as in the frames;
  // reason 1: left the domain, 2: density out of range), in id order within a step.
  static std::vector<std::string> lost_columns() {
    return {"step", "t", "id", "reason", "x", "y", "z", "vx", "vy", "vz", "rho"};
  }
  void lost(long long step, double t, std::vector<LostParticle> all) {
    std::sort(all.begin(), all.end(), [](const LostParticle& a, const LostParticle& b) { return a.id < b.id; });
    for (const auto& p : all)
      lost_.row({double(step), t, double(p.id), double(p.reason), p.pos[0], p.pos[1], p.pos[2], p.vel[0], p.vel[1],
                 p.vel[2], p.rho});
  }
  double seconds() const { return seconds_; }
  void add_seconds(double s) { seconds_ += s; }

 private:
  static std::string piece(const std::string& name, int rank) { return fmt::format("{}_p{:04d}.vtp", name, rank); }

  fs::path dir_;
  const CaseConfig& cfg_;
  RunGroup& group_;
  GaugeContext ctx_;
  MeasureQuery gauge_query_;
  MeasureSums gauge_sums_;
  std::vector<std::string> columns_;
  CsvWriter gauges_, lost_;
  PvdWriter pvd_;
  VtkHdfSeries series_;
  VtkHdfOptions hdf5_;
  double seconds_ = 0;
};

// The solver's device frames (model/device_frames.hpp), offered to the observer for as long as
// the loop runs: withdrawn on every way out, before the solver is destroyed.
class DeviceFramesOffer {
 public:
  DeviceFramesOffer(RunObserver* o, Solver& s) : o_(o) {
    if (o_) o_->offer_device_frames(s.device_frames());
  }
  ~DeviceFramesOffer() {
    if (o_) o_->offer_device_frames(nullptr);
  }
  DeviceFramesOffer(const DeviceFramesOffer&) = delete;
  DeviceFramesOffer& operator=(const DeviceFramesOffer&) = delete;

 private:
  RunObserver* o_;
};

// The time loop of Fig. 1 from the state `ls` until t_end, an interruption or a failure. Every
// process of a decomposed run runs it in step: the time step is reduced over them, and each
// decision to stop is taken together.
class TimeLoop {
 public:
  TimeLoop(const CaseConfig& cfg, const RunOptions& opt, Solver& solver, RunOutputs& out, RunMeasures& measures,
           LoopState& ls, size_t n_fluid_initial, RunGroup& group)
      : cfg_(cfg), opt_(opt), solver_(solver), out_(out), measures_(measures), ls_(ls), sched_(cfg.time),
        checkpoint_((fs::path(opt.out_dir) / "checkpoint.bin").string()), n_fluid_initial_(n_fluid_initial),
        group_(group) {}

  RunResult run() {
    RunResult res;
    const long long step0 = ls_.step;
    double particle_steps = 0;
    Progress progress(opt_.quiet || !group_.root(), opt_.progress_tty && isatty(STDERR_FILENO), ls_.t,
                      cfg_.time.t_end);
    const double ci = cfg_.time.checkpoint_interval;
    double next_checkpoint = ci > 0 ? (std::floor(ls_.t / ci) + 1) * ci : 0;
    const auto t_loop = Clock::now();
    double dt_first = 0;
    const DeviceFramesOffer offer(opt_.observer, solver_);  // withdrawn before the solver goes
    try {
      for (;;) {
        // Periodic checkpoint, taken where an interrupt's would be (before begin_step). The step
        // of the last output takes one too: a completed run's checkpoint is then, like every
        // other, the state before begin_step, and a run killed after writing it resumes, redoes
        // the last output and ends exactly as it would have. (Taken after that begin_step, as it
        // was, it held the half kick of the density pass, which a resume applied a second time.)
        // Nothing below changes t or next_out before the output, so "due" holds for both uses.
        const bool output_due = ls_.next_out < sched_.count() && ls_.t == sched_.time(ls_.next_out);
        const bool last_output = output_due && ls_.next_out + 1 == sched_.count();
        const bool periodic = ci > 0 && ls_.t >= next_checkpoint;
        if (periodic || last_output) checkpoint();
        if (periodic) next_checkpoint = (std::floor(ls_.t / ci) + 1) * ci;
        if (opt_.observer) opt_.observer->wait_while_paused();
        if (stop_requested(step0)) {
          interrupt(res, step0, t_loop);
          break;
        }
        group_.maybe_rebalance(solver_, ls_.step);
        // NNPS, density, EOS, kick (1/2), momentum, external forces: the state at t_n.
        const double dt_stable = solver_.begin_step(ls_.dt_prev);
        account_lost();
        measures_.step(solver_, ls_.t, ls_.step);  // the state at t_n, as the outputs see it
        if (dt_first == 0) dt_first = dt_stable;
        bool snapshot_now = false;
        if (output_due) {
          snapshot_now = output(sched_.is_frame(ls_.next_out), fmt::format("frame_{:06d}", ls_.next_out), true);
          ++ls_.next_out;
        }
        observe(ls_.next_out >= sched_.count(), snapshot_now, step0, t_loop);
        if (ls_.next_out >= sched_.count()) {
          res.status = "completed";
          res.exit_code = kExitCompleted;
          break;
        }
        double dt = cfg_.time.dt > 0 ? cfg_.time.dt : dt_stable;
        if (!(dt > 1e-6 * dt_first) || !std::isfinite(dt))
          throw SolverError(fmt::format("the time step collapsed to {:.3g} s (from {:.3g} s)", dt, dt_first));
        const double t_next = sched_.time(ls_.next_out);
        bool land = false;
        if (ls_.t + dt >= t_next) {
          dt = t_next - ls_.t;  // shorten the step to land exactly on the output time
          land = true;
        }
        solver_.end_step(dt);
        ls_.t = land ? t_next : ls_.t + dt;
        ls_.dt_prev = dt;
        ++ls_.step;
        const double n_now = double(solver_.n_fluid() + solver_.n_boundary());
        particle_steps += n_now;
        progress.update(ls_.t, ls_.step - step0, n_now * group_.size(), ls_.lost);
      }
    } catch (const SolverError& e) {
      fail(res, e.what());
    } catch (const std::exception& e) {
      // An output that cannot be written (disk full, quota, a vanished folder): what was written
      // before is complete (rows are flushed one by one, frames and checkpoints are atomic).
      fail(res, std::string("writing the output failed: ") + e.what());
    }
    try {
      measures_.flush();
    } catch (const std::exception& e) {
      if (res.status != "failed") fail(res, std::string("writing the output failed: ") + e.what());
    }
    res.wall_loop_s = since(t_loop);
    progress.finish();
    res.steps = ls_.step;
    res.t = ls_.t;
    // Counted over all particles, fluid and boundary, of every process, as DualSPHysics counts them.
    const double all_particle_steps = double(group_.sum((long long)particle_steps));
    res.particle_steps_per_s = res.wall_loop_s > 0 ? all_particle_steps / res.wall_loop_s : 0;
    return res;
  }

 private:
  void fail(RunResult& res, const std::string& why) {
    res.status = "failed";
    res.exit_code = kExitFailed;
    res.message = fmt::format("step {}, t = {:.9g} s: {}", ls_.step, ls_.t, why);
  }

  // Stopping is decided together: any process interrupted (SIGINT/SIGTERM reach every rank of an
  // mpirun), the step limit, or the live view.
  bool stop_requested(long long step0) {
    bool stop = g_interrupt.load() > 0 || (opt_.max_steps >= 0 && ls_.step - step0 >= opt_.max_steps) ||
                (opt_.observer && opt_.observer->stop_requested());
    return group_.any(stop);
  }

  // Interrupted: checkpoint the state as it is before begin_step (begin_step is a pure function
  // of it, so a resumed run continues bit for bit), then one more density/force pass for a
  // consistent last frame (not an output time, so not in the gauges), and stop.
  void interrupt(RunResult& res, long long step0, Clock::time_point t_loop) {
    checkpoint();
    solver_.begin_step(ls_.dt_prev);
    (void)solver_.take_lost();  // recomputed by the resumed run's first step
    output(true, fmt::format("last_step_{:08d}", ls_.step), false);
    observe(true, true, step0, t_loop);
    res.status = "interrupted";
    res.exit_code = kExitInterrupted;
    res.message = fmt::format("interrupted at step {}, t = {:.9g} s; resume with: gridsph run --resume {}", ls_.step,
                              ls_.t, opt_.out_dir);
  }

  // The particles the solvers removed in this begin_step go to lost_particles.csv; the run fails
  // once more than run.max_lost_fraction of the fluid is gone.
  void account_lost() {
    const std::vector<LostParticle> mine = solver_.take_lost();
    const long long count = group_.sum((long long)mine.size());
    if (count == 0) return;
    std::vector<LostParticle> all;
    for (const auto& b : group_.gather(to_bytes(mine))) append_from_bytes(b, all);
    if (group_.root()) out_.lost(ls_.step, ls_.t, all);
    ls_.lost += count;
    const double frac = double(ls_.lost) / double(std::max<size_t>(n_fluid_initial_, 1));
    if (frac > cfg_.run.max_lost_fraction) {
      std::string last;
      if (!all.empty()) {
        const LostParticle& p = all.back();
        last = fmt::format("; the last, particle {}, {} at ({:.6g}, {:.6g}, {:.6g})", p.id, lost_reason_text(p.reason),
                           p.pos[0], p.pos[1], p.pos[2]);
      }
      throw SolverError(fmt::format(
          "{} of {} fluid particles ({:.3g} %) have been removed, more than run.max_lost_fraction = {} allows{} "
          "(all in lost_particles.csv)",
          ls_.lost, n_fluid_initial_, 100 * frac, cfg_.run.max_lost_fraction, last));
    }
  }

  // The gauges are measured on the solver's backend; only a frame takes a snapshot. Returns
  // whether it took one.
  bool output(bool frame, const std::string& frame_name, bool gauges) {
    const auto t0 = Clock::now();
    measures_.flush();
    out_.add_seconds(since(t0));
    if (gauges) out_.gauges(solver_, ls_.t);
    if (!frame) return false;
    const auto t1 = Clock::now();
    solver_.snapshot(snap_);
    snap_.t = ls_.t;
    snap_.step = ls_.step;
    out_.add_seconds(since(t1));
    out_.frame(snap_, frame_name);
    ++ls_.frames;
    return true;
  }

  void checkpoint() {
    const auto t0 = Clock::now();
    measures_.flush();  // every row before the checkpoint is on disk with it
    write_checkpoint(checkpoint_, solver_, ls_, group_);
    out_.add_seconds(since(t0));
  }

  // The live view gets a copy of the state after the density/force pass, as the outputs do,
  // when it asks for one (or `force`: the last state of the run); the output's snapshot is reused
  // when one was taken at this step. Nothing here changes the run.
  void observe(bool force, bool snap_is_current, long long step0, Clock::time_point t_loop) {
    RunObserver* o = opt_.observer;
    if (!o || !(force || o->wants_frame(ls_.step))) return;
    const double el = since(t_loop);
    const LiveStats st{ls_.t, ls_.step, el > 0 ? double(ls_.step - step0) / el : 0, ls_.lost};
    if (o->takes_device_frames()) {  // staged on the device, no copy to the host
      o->submit_staged(st);
      return;
    }
    if (!snap_is_current) {
      solver_.snapshot(view_snap_);
      view_snap_.t = ls_.t;
      view_snap_.step = ls_.step;
    }
    o->submit(snap_is_current ? snap_ : view_snap_, st);
  }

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
};

}  // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

RunResult run_case(const CaseConfig& cfg, const RunOptions& opt) {
  SingleProcess single;
  return run_case(cfg, opt, single);
}

RunResult run_case(const CaseConfig& cfg, const RunOptions& opt, RunGroup& group) {
  const auto t_start = Clock::now();
  const fs::path dir(opt.out_dir);
  // The root prepares the folder; a refusal (InputError) reaches every process through the
  // collective after it, so all of them stop with exit 2 before anything runs.
  std::optional<InputError> refused;
  if (group.root()) {
    try {
      prepare_output_folder(opt.out_dir, opt.overwrite, opt.resume);
      if (!opt.resume) write_file_atomic((dir / "case.toml").string(), write_case_toml(cfg));
    } catch (const InputError& e) {
      refused = e;
    }
  }
  if (group.any(refused.has_value())) {
    if (refused) throw *refused;
    throw InputError(opt.out_dir, 0, "--out", opt.out_dir, "the root process refused the output folder");
  }

  const SolverSetup whole = build_setup(cfg);
  const SolverSetup setup = group.local_setup(whole);
  auto solver = make_solver(setup, cfg.run.backend, cfg.run.precision);
  solver->attach_exchange(group.exchange());
  RunOutputs out(dir, cfg, whole, group);
  RunMeasures measures(dir, cfg, whole, group);
  LoopState ls;
  if (opt.resume) {
    ls = read_checkpoint((dir / "checkpoint.bin").string(), *solver);
    const OutputSchedule sched(cfg.time);
    out.continue_after(ls.next_out > 0 ? sched.time(ls.next_out - 1) : -1.0, ls.step);
    measures.continue_after(ls.t, ls.dt_prev);
  } else {
    out.start_new();
    measures.start_new();
  }
  const long long step0 = ls.step;
  g_interrupt = 0;
  RunResult res = TimeLoop(cfg, opt, *solver, out, measures, ls, whole.n_fluid(), group).run();
  res.backend = solver->backend();
  res.precision = solver->precision();
  res.threads = setup.threads;
  res.fluid = size_t(group.sum((long long)solver->n_fluid()));
  res.boundary = whole.n_boundary();
  res.fluid_initial = whole.n_fluid();
  res.particles_lost = ls.lost;
  res.wall_total_s = since(t_start);

  RunFacts facts;
  facts.steps_this_run = ls.step - step0;
  facts.frames = ls.frames;
  facts.output_seconds = out.seconds();
  facts.measure_seconds = measures.seconds();
  facts.resumed = opt.resume;
  facts.parallel = group.report();
  if (group.root()) {
    try {
      write_run_json(opt.out_dir, cfg, setup, *solver, res, facts);
    } catch (const std::exception& e) {
      res.status = "failed";
      res.exit_code = kExitFailed;
      res.message += (res.message.empty() ? "" : "; ") + std::string("run.json could not be written: ") + e.what();
    }
    print_run_summary(res, facts, opt.out_dir, opt.quiet);
  }
  return res;
}

}  // namespace gridsph
