#include "run/time_loop.hpp"

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fmt/format.h>

#include "model/run_observer.hpp"

namespace gridsph {
namespace {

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

}  // namespace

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

TimeLoop::TimeLoop(const CaseConfig& cfg, const RunOptions& opt, Solver& solver, RunOutputs& out,
                   RunMeasures& measures, LoopState& ls, size_t n_fluid_initial, RunGroup& group)
    : cfg_(cfg), opt_(opt), solver_(solver), out_(out), measures_(measures), ls_(ls), sched_(cfg.time),
      checkpoint_((std::filesystem::path(opt.out_dir) / "checkpoint.bin").string()), n_fluid_initial_(n_fluid_initial),
      group_(group), step0_(ls.step),
      progress_(opt.quiet || !group.root(), opt.progress_tty && isatty(STDERR_FILENO), ls.t, cfg.time.t_end),
      t_loop_(Clock::now()), offer_(std::make_unique<DeviceFramesOffer>(opt.observer, solver)) {
  const double ci = cfg_.time.checkpoint_interval;
  next_checkpoint_ = ci > 0 ? (std::floor(ls_.t / ci) + 1) * ci : 0;
}

TimeLoop::~TimeLoop() = default;

bool TimeLoop::advance() {
  if (ended_) return false;
  try {
    if (pass()) return true;
  } catch (const SolverError& e) {
    fail(e.what());
  } catch (const std::exception& e) {
    // An output that cannot be written (disk full, quota, a vanished folder): what was written
    // before is complete (rows are flushed one by one, frames and checkpoints are atomic).
    fail(std::string("writing the output failed: ") + e.what());
  }
  ended_ = true;
  offer_.reset();
  try {
    measures_.flush();
  } catch (const std::exception& e) {
    if (res_.status != "failed") fail(std::string("writing the output failed: ") + e.what());
  }
  res_.wall_loop_s = since(t_loop_);
  progress_.finish();
  return false;
}

bool TimeLoop::pass() {
  // Periodic checkpoint, taken where an interrupt's would be (before begin_step). The step
  // of the last output takes one too: a completed run's checkpoint is then, like every
  // other, the state before begin_step, and a run killed after writing it resumes, redoes
  // the last output and ends exactly as it would have. (Taken after that begin_step, as it
  // was, it held the half kick of the density pass, which a resume applied a second time.)
  // Nothing below changes t or next_out before the output, so "due" holds for both uses.
  const double ci = cfg_.time.checkpoint_interval;
  const bool output_due = ls_.next_out < sched_.count() && ls_.t == sched_.time(ls_.next_out);
  const bool last_output = output_due && ls_.next_out + 1 == sched_.count();
  const bool periodic = ci > 0 && ls_.t >= next_checkpoint_;
  if (periodic || last_output) checkpoint();
  if (periodic) next_checkpoint_ = (std::floor(ls_.t / ci) + 1) * ci;
  if (opt_.observer) opt_.observer->wait_while_paused();
  if (stop_requested()) {
    interrupt();
    return false;
  }
  group_.maybe_rebalance(solver_, ls_.step);
  // NNPS, density, EOS, kick (1/2), momentum, external forces: the state at t_n.
  const double dt_stable = solver_.begin_step(ls_.dt_prev);
  account_lost();
  measures_.step(solver_, ls_.t, ls_.step);  // the state at t_n, as the outputs see it
  if (dt_first_ == 0) dt_first_ = dt_stable;
  bool snapshot_now = false;
  if (output_due) {
    snapshot_now = output(sched_.is_frame(ls_.next_out), fmt::format("frame_{:06d}", ls_.next_out), true);
    ++ls_.next_out;
  }
  observe(ls_.next_out >= sched_.count(), snapshot_now);
  if (ls_.next_out >= sched_.count()) {
    res_.status = "completed";
    res_.exit_code = kExitCompleted;
    return false;
  }
  double dt = cfg_.time.dt > 0 ? cfg_.time.dt : dt_stable;
  if (!(dt > 1e-6 * dt_first_) || !std::isfinite(dt))
    throw SolverError(fmt::format("the time step collapsed to {:.3g} s (from {:.3g} s)", dt, dt_first_));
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
  particle_steps_ += n_now;
  progress_.update(ls_.t, ls_.step - step0_, n_now * group_.size(), ls_.lost);
  return true;
}

RunResult TimeLoop::result() {
  RunResult res = res_;
  if (!ended_) res.wall_loop_s = since(t_loop_);
  res.steps = ls_.step;
  res.t = ls_.t;
  // Counted over all particles, fluid and boundary, of every process, as DualSPHysics counts them.
  const double all_particle_steps = double(group_.sum((long long)particle_steps_));
  res.particle_steps_per_s = res.wall_loop_s > 0 ? all_particle_steps / res.wall_loop_s : 0;
  return res;
}

void TimeLoop::fail(const std::string& why) {
  res_.status = "failed";
  res_.exit_code = kExitFailed;
  res_.message = fmt::format("step {}, t = {:.9g} s: {}", ls_.step, ls_.t, why);
}

// Stopping is decided together: any process interrupted (SIGINT/SIGTERM reach every rank of an
// mpirun), the step limit, the live view, or request_stop().
bool TimeLoop::stop_requested() {
  bool stop = stop_ || (opt_.interrupt && opt_.interrupt->load() > 0) ||
              (opt_.max_steps >= 0 && ls_.step - step0_ >= opt_.max_steps) ||
              (opt_.observer && opt_.observer->stop_requested());
  return group_.any(stop);
}

// Interrupted: checkpoint the state as it is before begin_step (begin_step is a pure function
// of it, so a resumed run continues bit for bit), then one more density/force pass for a
// consistent last frame (not an output time, so not in the gauges), and stop.
void TimeLoop::interrupt() {
  checkpoint();
  solver_.begin_step(ls_.dt_prev);
  (void)solver_.take_lost();  // recomputed by the resumed run's first step
  output(true, fmt::format("last_step_{:08d}", ls_.step), false);
  observe(true, true);
  res_.status = "interrupted";
  res_.exit_code = kExitInterrupted;
  res_.message = fmt::format("interrupted at step {}, t = {:.9g} s; resume with: gridsph run --resume {}", ls_.step,
                             ls_.t, opt_.out_dir);
}

// The particles the solvers removed in this begin_step go to lost_particles.csv; the run fails
// once more than run.max_lost_fraction of the fluid is gone.
void TimeLoop::account_lost() {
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

// The gauges are measured on the solver's backend; only a frame takes a snapshot (and only when
// there is a folder to write it to). Returns whether it took one.
bool TimeLoop::output(bool frame, const std::string& frame_name, bool gauges) {
  const auto t0 = Clock::now();
  measures_.flush();
  out_.add_seconds(since(t0));
  if (gauges) out_.gauges(solver_, ls_.t);
  if (!frame || !out_.writes()) return false;
  const auto t1 = Clock::now();
  solver_.snapshot(snap_);
  snap_.t = ls_.t;
  snap_.step = ls_.step;
  out_.add_seconds(since(t1));
  out_.frame(snap_, frame_name);
  ++ls_.frames;
  return true;
}

void TimeLoop::checkpoint() {
  if (!out_.writes()) return;
  checkpoint_to(checkpoint_);
}

void TimeLoop::checkpoint_to(const std::string& path) {
  const auto t0 = Clock::now();
  measures_.flush();  // every row before the checkpoint is on disk with it
  write_checkpoint(path, solver_, ls_, group_);
  out_.add_seconds(since(t0));
}

void TimeLoop::flush_measures() { measures_.flush(); }

// The live view gets a copy of the state after the density/force pass, as the outputs do,
// when it asks for one (or `force`: the last state of the run); the output's snapshot is reused
// when one was taken at this step. Nothing here changes the run.
void TimeLoop::observe(bool force, bool snap_is_current) {
  RunObserver* o = opt_.observer;
  if (!o || !(force || o->wants_frame(ls_.step))) return;
  const double el = since(t_loop_);
  const LiveStats st{ls_.t, ls_.step, el > 0 ? double(ls_.step - step0_) / el : 0, ls_.lost};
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

}  // namespace gridsph
