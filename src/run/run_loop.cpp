#include "run/run_loop.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fmt/format.h>

#include "case/case_reader.hpp"
#include "case/particle_builder.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_writer.hpp"
#include "io/vtk_writer.hpp"
#include "measure/gauges.hpp"
#include "model/solver.hpp"
#include "run/checkpoint_file.hpp"
#include "run/make_solver.hpp"
#include "run/output_folder.hpp"
#include "run/output_schedule.hpp"
#include "run/progress.hpp"
#include "model/run_observer.hpp"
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

// The files a run writes while it goes: gauges.csv, the frames and frames.pvd. On a resumed run
// they continue where the checkpoint left off (later rows and frames are dropped).
class RunOutputs {
 public:
  RunOutputs(const fs::path& dir, const CaseConfig& cfg, const SolverSetup& setup)
      : dir_(dir),
        cfg_(cfg),
        ctx_(make_gauge_context(cfg, setup)),
        columns_(gauge_columns(cfg.gauges, cfg.dim)),
        pvd_((dir / "frames.pvd").string()) {}

  void start_new() {
    gauges_.open((dir_ / "gauges.csv").string(), columns_);
    lost_.open((dir_ / "lost_particles.csv").string(), lost_columns());
  }
  // last_out: the last output time written; step: the checkpoint's step (the removals of that
  // step and later are recomputed).
  void continue_after(double last_out, long long step) {
    gauges_.open_append((dir_ / "gauges.csv").string(), columns_, last_out);
    lost_.open_append((dir_ / "lost_particles.csv").string(), lost_columns(), double(step) - 0.5);
    if (fs::exists(pvd_.path())) {
      pvd_ = PvdWriter::load(pvd_.path());
      pvd_.truncate_after(last_out);
    }
  }
  // A frame of the snapshot (already taken) under frames/<name>.
  void frame(const Snapshot& snap, const std::string& name) {
    const auto t0 = Clock::now();
    write_vtp((dir_ / "frames" / name).string(), snap);
    pvd_.add(snap.t, "frames/" + name);
    pvd_.write();
    seconds_ += since(t0);
  }
  void gauges(const Snapshot& snap) {
    const auto t0 = Clock::now();
    gauges_.row(measure_gauges(snap, cfg_.gauges, ctx_));
    seconds_ += since(t0);
  }
  // lost_particles.csv: one row per removed particle (positions absolute, as in the frames;
  // reason 1: left the domain, 2: density out of range).
  static std::vector<std::string> lost_columns() {
    return {"step", "t", "id", "reason", "x", "y", "z", "vx", "vy", "vz", "rho"};
  }
  void lost(long long step, double t, const LostParticle& p) {
    lost_.row({double(step), t, double(p.id), double(p.reason), p.pos[0], p.pos[1], p.pos[2], p.vel[0], p.vel[1],
               p.vel[2], p.rho});
  }
  double seconds() const { return seconds_; }
  void add_seconds(double s) { seconds_ += s; }

 private:
  fs::path dir_;
  const CaseConfig& cfg_;
  GaugeContext ctx_;
  std::vector<std::string> columns_;
  CsvWriter gauges_, lost_;
  PvdWriter pvd_;
  double seconds_ = 0;
};

// The time loop of Fig. 1 from the state `ls` until t_end, an interruption or a failure.
class TimeLoop {
 public:
  TimeLoop(const CaseConfig& cfg, const RunOptions& opt, Solver& solver, RunOutputs& out, LoopState& ls,
           size_t n_fluid_initial)
      : cfg_(cfg), opt_(opt), solver_(solver), out_(out), ls_(ls), sched_(cfg.time),
        checkpoint_((fs::path(opt.out_dir) / "checkpoint.bin").string()), n_fluid_initial_(n_fluid_initial) {}

  RunResult run() {
    RunResult res;
    const long long step0 = ls_.step;
    double particle_steps = 0;
    Progress progress(opt_.quiet, opt_.progress_tty && isatty(STDERR_FILENO), cfg_.time.t_end);
    const double ci = cfg_.time.checkpoint_interval;
    double next_checkpoint = ci > 0 ? (std::floor(ls_.t / ci) + 1) * ci : 0;
    const auto t_loop = Clock::now();
    double dt_first = 0;
    try {
      for (;;) {
        // Periodic checkpoint, taken where an interrupt's would be (before begin_step).
        if (ci > 0 && ls_.t >= next_checkpoint) {
          checkpoint();
          next_checkpoint = (std::floor(ls_.t / ci) + 1) * ci;
        }
        if (opt_.observer) opt_.observer->wait_while_paused();
        if (stop_requested(step0)) {
          interrupt(res, step0, t_loop);
          break;
        }
        // NNPS, density, EOS, kick (1/2), momentum, external forces: the state at t_n.
        const double dt_stable = solver_.begin_step(ls_.dt_prev);
        account_lost();
        if (dt_first == 0) dt_first = dt_stable;
        bool output_now = false;
        if (ls_.next_out < sched_.count() && ls_.t == sched_.time(ls_.next_out)) {
          output(sched_.is_frame(ls_.next_out), fmt::format("frame_{:06d}.vtp", ls_.next_out), true);
          ++ls_.next_out;
          output_now = true;
        }
        observe(ls_.next_out >= sched_.count(), output_now, step0, t_loop);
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
        progress.update(ls_.t, ls_.step - step0, n_now, ls_.lost);
      }
      if (res.status == "completed") checkpoint();
    } catch (const SolverError& e) {
      fail(res, e.what());
    } catch (const std::exception& e) {
      // An output that cannot be written (disk full, quota, a vanished folder): what was written
      // before is complete (rows are flushed one by one, frames and checkpoints are atomic).
      fail(res, std::string("writing the output failed: ") + e.what());
    }
    res.wall_loop_s = since(t_loop);
    progress.finish();
    res.steps = ls_.step;
    res.t = ls_.t;
    // Counted over all particles, fluid and boundary, as DualSPHysics counts them.
    res.particle_steps_per_s = res.wall_loop_s > 0 ? particle_steps / res.wall_loop_s : 0;
    return res;
  }

 private:
  void fail(RunResult& res, const std::string& why) {
    res.status = "failed";
    res.exit_code = kExitFailed;
    res.message = fmt::format("step {}, t = {:.9g} s: {}", ls_.step, ls_.t, why);
  }

  bool stop_requested(long long step0) {
    if (g_interrupt.load() > 0) return true;
    if (opt_.max_steps >= 0 && ls_.step - step0 >= opt_.max_steps) return true;
    return opt_.observer && opt_.observer->stop_requested();
  }

  // Interrupted: checkpoint the state as it is before begin_step (begin_step is a pure function
  // of it, so a resumed run continues bit for bit), then one more density/force pass for a
  // consistent last frame (not an output time, so not in the gauges), and stop.
  void interrupt(RunResult& res, long long step0, Clock::time_point t_loop) {
    checkpoint();
    solver_.begin_step(ls_.dt_prev);
    output(true, fmt::format("last_step_{:08d}.vtp", ls_.step), false);
    observe(true, true, step0, t_loop);
    res.status = "interrupted";
    res.exit_code = kExitInterrupted;
    res.message = fmt::format("interrupted at step {}, t = {:.9g} s; resume with: gridsph run --resume {}", ls_.step,
                              ls_.t, opt_.out_dir);
  }

  // The particles the solver removed in this begin_step go to lost_particles.csv; the run fails
  // once more than run.max_lost_fraction of the fluid is gone.
  void account_lost() {
    const std::vector<LostParticle> lost = solver_.take_lost();
    if (lost.empty()) return;
    for (const auto& p : lost) out_.lost(ls_.step, ls_.t, p);
    ls_.lost += (long long)lost.size();
    const double frac = double(ls_.lost) / double(std::max<size_t>(n_fluid_initial_, 1));
    if (frac > cfg_.run.max_lost_fraction) {
      const LostParticle& p = lost.back();
      throw SolverError(fmt::format(
          "{} of {} fluid particles ({:.3g} %) have been removed, more than run.max_lost_fraction = {} allows; the "
          "last, particle {}, {} at ({:.6g}, {:.6g}, {:.6g}) (all in lost_particles.csv)",
          ls_.lost, n_fluid_initial_, 100 * frac, cfg_.run.max_lost_fraction, p.id, lost_reason_text(p.reason),
          p.pos[0], p.pos[1], p.pos[2]));
    }
  }

  void output(bool frame, const std::string& frame_name, bool gauges) {
    const auto t0 = Clock::now();
    solver_.snapshot(snap_);
    snap_.t = ls_.t;
    snap_.step = ls_.step;
    out_.add_seconds(since(t0));
    if (frame) {
      out_.frame(snap_, frame_name);
      ++ls_.frames;
    }
    if (gauges) out_.gauges(snap_);
  }

  void checkpoint() {
    const auto t0 = Clock::now();
    write_checkpoint(checkpoint_, solver_, ls_);
    out_.add_seconds(since(t0));
  }

  // The live view gets a copy of the state after the density/force pass, as the outputs do,
  // when it asks for one (or `force`: the last state of the run); the output's snapshot is reused
  // when one was taken at this step. Nothing here changes the run.
  void observe(bool force, bool snap_is_current, long long step0, Clock::time_point t_loop) {
    RunObserver* o = opt_.observer;
    if (!o || !(force || o->wants_frame(ls_.step))) return;
    if (!snap_is_current) {
      solver_.snapshot(view_snap_);
      view_snap_.t = ls_.t;
      view_snap_.step = ls_.step;
    }
    const double el = since(t_loop);
    o->submit(snap_is_current ? snap_ : view_snap_,
              LiveStats{ls_.t, ls_.step, el > 0 ? double(ls_.step - step0) / el : 0, ls_.lost});
  }

  const CaseConfig& cfg_;
  const RunOptions& opt_;
  Solver& solver_;
  RunOutputs& out_;
  LoopState& ls_;
  const OutputSchedule sched_;
  const std::string checkpoint_;
  const size_t n_fluid_initial_;
  Snapshot snap_, view_snap_;
};

}  // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

RunResult run_case(const CaseConfig& cfg, const RunOptions& opt) {
  const auto t_start = Clock::now();
  prepare_output_folder(opt.out_dir, opt.overwrite, opt.resume);
  const fs::path dir(opt.out_dir);
  if (!opt.resume) write_file_atomic((dir / "case.toml").string(), write_case_toml(cfg));

  const SolverSetup setup = build_setup(cfg);
  auto solver = make_solver(setup, cfg.run.backend, cfg.run.precision);
  RunOutputs out(dir, cfg, setup);
  LoopState ls;
  if (opt.resume) {
    ls = read_checkpoint((dir / "checkpoint.bin").string(), *solver);
    const OutputSchedule sched(cfg.time);
    out.continue_after(ls.next_out > 0 ? sched.time(ls.next_out - 1) : -1.0, ls.step);
  } else {
    out.start_new();
  }
  const long long step0 = ls.step;
  g_interrupt = 0;
  RunResult res = TimeLoop(cfg, opt, *solver, out, ls, setup.n_fluid()).run();
  res.backend = solver->backend();
  res.precision = solver->precision();
  res.threads = setup.threads;
  res.fluid = solver->n_fluid();
  res.fluid_initial = setup.n_fluid();
  res.particles_lost = ls.lost;
  res.boundary = solver->n_boundary();
  res.wall_total_s = since(t_start);

  RunFacts facts;
  facts.steps_this_run = ls.step - step0;
  facts.frames = ls.frames;
  facts.output_seconds = out.seconds();
  facts.resumed = opt.resume;
  try {
    write_run_json(opt.out_dir, cfg, setup, *solver, res, facts);
  } catch (const std::exception& e) {
    res.status = "failed";
    res.exit_code = kExitFailed;
    res.message += (res.message.empty() ? "" : "; ") + std::string("run.json could not be written: ") + e.what();
  }
  print_run_summary(res, facts, opt.out_dir, opt.quiet);
  return res;
}

}  // namespace gridsph
