#include "sim/run_loop.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "case/case_reader.hpp"
#include "case/input_error.hpp"
#include "case/particle_builder.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_writer.hpp"
#include "io/vtk_writer.hpp"
#include "measure/gauges.hpp"
#include "sim/output_schedule.hpp"
#include "sim/progress.hpp"
#include "sim/run_observer.hpp"
#include "sim/solver.hpp"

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

constexpr char kCheckpointMagic[8] = {'G', 'R', 'I', 'D', 'S', 'P', 'H', '1'};

// The loop's own state, saved with the solver's so a resumed run continues exactly.
struct LoopState {
  double t = 0;
  double dt_prev = 0;
  long long step = 0;
  long long next_out = 0;  // index of the next output time
  long long frames = 0;    // frames written
};

void write_checkpoint(const std::string& path, const Solver& s, const LoopState& ls) {
  std::ostringstream o(std::ios::binary);
  o.write(kCheckpointMagic, 8);
  const std::string prec = s.precision();
  const uint32_t len = uint32_t(prec.size()), dim = uint32_t(s.dim());
  o.write(reinterpret_cast<const char*>(&len), 4);
  o.write(prec.data(), len);
  o.write(reinterpret_cast<const char*>(&dim), 4);
  o.write(reinterpret_cast<const char*>(&ls), sizeof ls);
  s.save_state(o);
  write_file_atomic(path, o.str());
}

LoopState read_checkpoint(const std::string& path, Solver& s) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "", "no checkpoint to resume from");
  char magic[8];
  in.read(magic, 8);
  if (!in || std::string(magic, 8) != std::string(kCheckpointMagic, 8))
    throw InputError(path, 0, "", "", "not a gridsph checkpoint");
  uint32_t len = 0, dim = 0;
  in.read(reinterpret_cast<char*>(&len), 4);
  std::string prec(len, '\0');
  in.read(prec.data(), len);
  in.read(reinterpret_cast<char*>(&dim), 4);
  if (prec != s.precision() || int(dim) != s.dim())
    throw InputError(path, 0, "run.precision", prec,
                     fmt::format("the checkpoint was written in {} precision, {}D; the case asks for {}, {}D",
                                 prec, dim, s.precision(), s.dim()));
  LoopState ls;
  in.read(reinterpret_cast<char*>(&ls), sizeof ls);
  try {
    s.load_state(in);
  } catch (const std::exception& e) {
    throw InputError(path, 0, "", "", e.what());
  }
  return ls;
}

// Refuse to clobber a folder that holds something else than a gridsph run.
void prepare_out_dir(const RunOptions& opt) {
  const fs::path dir(opt.out_dir);
  if (opt.resume) {
    if (!fs::exists(dir / "checkpoint.bin"))
      throw InputError(opt.out_dir, 0, "--resume", opt.out_dir, "the folder holds no checkpoint.bin");
    return;
  }
  if (fs::exists(dir) && !fs::is_empty(dir)) {
    if (!opt.overwrite)
      throw InputError(opt.out_dir, 0, "--out", opt.out_dir,
                       "the output folder exists and is not empty (use --overwrite to replace it)");
    if (!fs::exists(dir / "case.toml") && !fs::exists(dir / "run.json"))
      throw InputError(opt.out_dir, 0, "--out", opt.out_dir,
                       "refusing to overwrite a folder that is not a gridsph output folder");
    fs::remove_all(dir);
  }
  fs::create_directories(dir / "frames");
}

}  // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

RunResult run_case(const CaseConfig& cfg, const RunOptions& opt) {
  const auto t_start = Clock::now();
  prepare_out_dir(opt);
  const fs::path dir(opt.out_dir);
  if (!opt.resume) write_file_atomic((dir / "case.toml").string(), write_case_toml(cfg));

  const SolverSetup setup = build_setup(cfg);
  auto solver = make_solver(setup, cfg.run.backend, cfg.run.precision);
  const OutputSchedule sched(cfg.time);

  GaugeContext gctx;
  gctx.dim = cfg.dim;
  for (int d = 0; d < 3; ++d) gctx.origin[d] = cfg.origin[d];
  gctx.h = setup.physics.h;
  gctx.dx = cfg.dx;
  gctx.mass = setup.physics.mass;
  gctx.g = std::sqrt(setup.physics.gravity[0] * setup.physics.gravity[0] +
                     setup.physics.gravity[1] * setup.physics.gravity[1] +
                     setup.physics.gravity[2] * setup.physics.gravity[2]);
  const auto columns = gauge_columns(cfg.gauges, cfg.dim);

  LoopState ls;
  CsvWriter gauges;
  PvdWriter pvd((dir / "frames.pvd").string());
  const std::string gauges_path = (dir / "gauges.csv").string();
  if (opt.resume) {
    ls = read_checkpoint((dir / "checkpoint.bin").string(), *solver);
    const double last_out = ls.next_out > 0 ? sched.time(ls.next_out - 1) : -1.0;
    gauges.open_append(gauges_path, columns, last_out);
    if (fs::exists(pvd.path())) {
      pvd = PvdWriter::load(pvd.path());
      pvd.truncate_after(last_out);
    }
  } else {
    gauges.open(gauges_path, columns);
  }

  RunResult res;
  Progress progress(opt.quiet, opt.progress_tty && isatty(STDERR_FILENO), cfg.time.t_end);
  double out_seconds = 0;
  Snapshot snap;
  const long long step0 = ls.step;
  const size_t n_all = solver->n_fluid() + solver->n_boundary();
  g_interrupt = 0;

  auto write_outputs = [&](bool frame, const std::string& frame_name) {
    const auto t0 = Clock::now();
    solver->snapshot(snap);
    snap.t = ls.t;
    snap.step = ls.step;
    if (frame) {
      write_vtp((dir / "frames" / frame_name).string(), snap);
      pvd.add(ls.t, "frames/" + frame_name);
      pvd.write();
      ++ls.frames;
    }
    out_seconds += since(t0);
    return t0;
  };

  double next_checkpoint = cfg.time.checkpoint_interval > 0
                               ? (std::floor(ls.t / cfg.time.checkpoint_interval) + 1) * cfg.time.checkpoint_interval
                               : 0;
  const auto t_loop = Clock::now();
  // The observer (--view) gets a copy of the state after the density/force pass, as the
  // outputs do; `snap` is reused when an output took it at this step. Nothing here changes the run.
  Snapshot view_snap;
  auto observe = [&](bool force, bool snap_is_current) {
    if (!opt.observer || !(force || opt.observer->wants_frame(ls.step))) return;
    if (!snap_is_current) {
      solver->snapshot(view_snap);
      view_snap.t = ls.t;
      view_snap.step = ls.step;
    }
    const double el = since(t_loop);
    opt.observer->submit(snap_is_current ? snap : view_snap,
                         LiveStats{ls.t, ls.step, el > 0 ? double(ls.step - step0) / el : 0, 0});
  };
  double dt_first = 0;
  try {
    for (;;) {
      // Periodic checkpoint, taken where an interrupt's would be (before begin_step).
      if (cfg.time.checkpoint_interval > 0 && ls.t >= next_checkpoint) {
        const auto t0 = Clock::now();
        write_checkpoint((dir / "checkpoint.bin").string(), *solver, ls);
        next_checkpoint = (std::floor(ls.t / cfg.time.checkpoint_interval) + 1) * cfg.time.checkpoint_interval;
        out_seconds += since(t0);
      }
      if (opt.observer) opt.observer->wait_while_paused();
      const bool stop_now = g_interrupt.load() > 0 || (opt.max_steps >= 0 && ls.step - step0 >= opt.max_steps) ||
                            (opt.observer && opt.observer->stop_requested());
      if (stop_now) {
        // Interrupted: checkpoint the state as it is before begin_step (begin_step is a pure
        // function of it, so a resumed run continues bit for bit), then one more density/force
        // pass for a consistent last frame (not an output time, so not in the gauges), and stop.
        write_checkpoint((dir / "checkpoint.bin").string(), *solver, ls);
        solver->begin_step(ls.dt_prev);
        write_outputs(true, fmt::format("last_step_{:08d}.vtp", ls.step));
        observe(true, true);
        res.status = "interrupted";
        res.exit_code = kExitInterrupted;
        res.message = fmt::format("interrupted at step {}, t = {:.9g} s; resume with: gridsph run --resume {}",
                                  ls.step, ls.t, opt.out_dir);
        break;
      }
      // NNPS, density, EOS, kick (1/2), momentum, external forces: the state at t_n.
      const double dt_stable = solver->begin_step(ls.dt_prev);
      if (dt_first == 0) dt_first = dt_stable;

      bool output_now = false;
      if (ls.next_out < sched.count() && ls.t == sched.time(ls.next_out)) {
        output_now = true;
        const bool frame = sched.is_frame(ls.next_out);
        write_outputs(frame, fmt::format("frame_{:06d}.vtp", ls.next_out));
        const auto t0 = Clock::now();
        gauges.row(measure_gauges(snap, cfg.gauges, gctx));
        out_seconds += since(t0);
        ++ls.next_out;
      }
      observe(ls.next_out >= sched.count(), output_now);
      if (ls.next_out >= sched.count()) {
        res.status = "completed";
        res.exit_code = kExitCompleted;
        break;
      }
      double dt = cfg.time.dt > 0 ? cfg.time.dt : dt_stable;
      if (!(dt > 1e-6 * dt_first) || !std::isfinite(dt))
        throw SolverError(fmt::format("the time step collapsed to {:.3g} s (from {:.3g} s)", dt, dt_first));
      const double t_next = sched.time(ls.next_out);
      bool land = false;
      if (ls.t + dt >= t_next) {
        dt = t_next - ls.t;  // shorten the step to land exactly on the output time
        land = true;
      }
      solver->end_step(dt);
      ls.t = land ? t_next : ls.t + dt;
      ls.dt_prev = dt;
      ++ls.step;
      progress.update(ls.t, ls.step - step0, double(n_all));
    }
  } catch (const SolverError& e) {
    res.status = "failed";
    res.exit_code = kExitFailed;
    res.message = fmt::format("step {}, t = {:.9g} s: {}", ls.step, ls.t, e.what());
  }
  res.wall_loop_s = since(t_loop);
  progress.finish();
  if (res.status == "completed") write_checkpoint((dir / "checkpoint.bin").string(), *solver, ls);

  res.steps = ls.step;
  res.t = ls.t;
  res.wall_total_s = since(t_start);
  const long long steps_here = ls.step - step0;
  // Counted over all particles, fluid and boundary, as DualSPHysics counts them; the fluid-only
  // figure is in run.json too.
  res.particle_steps_per_s = res.wall_loop_s > 0 ? double(steps_here) * double(n_all) / res.wall_loop_s : 0;

  const PhaseTimes pt = solver->times();
  nlohmann::json j;
  j["program"] = "gridsph";
  j["version"] = GRIDSPH_VERSION;
  j["case"] = {{"name", cfg.name}, {"source", cfg.source}, {"dimension", cfg.dim},
               {"origin", {cfg.origin[0], cfg.origin[1], cfg.origin[2]}}};
  j["precision"] = solver->precision();
  j["backend"] = solver->backend();
  j["threads"] = setup.threads;
  j["particles"] = {{"fluid", solver->n_fluid()}, {"boundary", solver->n_boundary()}};
  j["h"] = setup.physics.h;
  j["c0"] = setup.physics.c0;
  j["mass"] = setup.physics.mass;
  j["steps"] = ls.step;
  j["steps_this_run"] = steps_here;
  j["resumed"] = opt.resume;
  j["t_end"] = cfg.time.t_end;
  j["simulated_time"] = ls.t;
  j["frames"] = ls.frames;
  j["wall_time_s"] = {{"total", res.wall_total_s},
                      {"loop", res.wall_loop_s},
                      {"solver", pt.total()},
                      {"neighbour_search", pt.search},
                      {"density", pt.density},
                      {"forces", pt.forces},
                      {"integrate", pt.integrate},
                      {"output", out_seconds}};
  j["particle_steps_per_s"] = res.particle_steps_per_s;
  j["fluid_particle_steps_per_s"] =
      res.wall_loop_s > 0 ? double(steps_here) * double(solver->n_fluid()) / res.wall_loop_s : 0;
  j["bytes_per_particle"] = solver->bytes_per_particle();
  j["particles_lost"] = res.status == "failed" && res.message.find("left the domain") != std::string::npos ? 1 : 0;
  j["status"] = res.status;
  j["exit_code"] = res.exit_code;
  j["message"] = res.message;
  write_file_atomic((dir / "run.json").string(), j.dump(2) + "\n");

  if (!opt.quiet || res.exit_code != 0) {
    if (res.exit_code == kExitCompleted)
      fmt::print(stderr, "gridsph: completed {} steps to t = {:.6g} s in {:.2f} s ({:.3g} particle-steps/s); output in {}\n",
                 steps_here, ls.t, res.wall_loop_s, res.particle_steps_per_s, opt.out_dir);
    else
      fmt::print(stderr, "gridsph: {}: {}\n", res.status, res.message);
  }
  return res;
}

}  // namespace gridsph
