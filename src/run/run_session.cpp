#include "run/run_session.hpp"

#include <filesystem>
#include <optional>
#include <stdexcept>

#include "case/case_reader.hpp"
#include "case/input_error.hpp"
#include "case/particle_builder.hpp"
#include "io/atomic_file.hpp"
#include "run/make_solver.hpp"
#include "run/output_folder.hpp"
#include "run/output_schedule.hpp"
#include "run/run_report.hpp"
#include "run/time_loop.hpp"

namespace fs = std::filesystem;

namespace gridsph {
namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

RunSession::RunSession(const CaseConfig& cfg, const RunOptions& opt, RunGroup& group)
    : t_start_(Clock::now()), cfg_(cfg), opt_(opt), group_(&group) {
  start();
}

RunSession::RunSession(const CaseConfig& cfg, const RunOptions& opt)
    : t_start_(Clock::now()), cfg_(cfg), opt_(opt), own_group_(std::make_unique<SingleProcess>()),
      group_(own_group_.get()) {
  start();
}

RunSession::~RunSession() = default;

// The root prepares the folder; a refusal (InputError) reaches every process through the
// collective after it, so all of them stop with exit 2 before anything runs.
void RunSession::prepare_folder() {
  std::optional<InputError> refused;
  if (group_->root() && !opt_.out_dir.empty()) {
    try {
      prepare_output_folder(opt_.out_dir, opt_.overwrite, opt_.resume);
      if (!opt_.resume) write_file_atomic((fs::path(opt_.out_dir) / "case.toml").string(), write_case_toml(cfg_));
    } catch (const InputError& e) {
      refused = e;
    }
  }
  if (group_->any(refused.has_value())) {
    if (refused) throw *refused;
    throw InputError(opt_.out_dir, 0, "--out", opt_.out_dir, "the root process refused the output folder");
  }
}

void RunSession::start() {
  prepare_folder();
  whole_ = build_setup(cfg_);
  build();
}

// The solver from whole_, its outputs and measures, restored from the checkpoint when resuming.
void RunSession::build() {
  const fs::path dir(opt_.out_dir);
  loop_.reset();  // it refers to what is rebuilt below
  setup_ = group_->local_setup(whole_);
  solver_ = make_solver(setup_, cfg_.run.backend, cfg_.run.precision);
  solver_->attach_exchange(group_->exchange());
  out_ = std::make_unique<RunOutputs>(dir, cfg_, whole_, *group_);
  measures_ = std::make_unique<RunMeasures>(dir, cfg_, whole_, *group_);
  if (opt_.keep_measure_rows) measures_->keep_rows();
  const bool files = !opt_.out_dir.empty();
  if (opt_.resume) {
    const std::string from = opt_.resume_from.empty() ? (dir / "checkpoint.bin").string() : opt_.resume_from;
    ls_ = read_checkpoint(from, *solver_);
    if (files) {
      const OutputSchedule sched(cfg_.time);
      out_->continue_after(ls_.next_out > 0 ? sched.time(ls_.next_out - 1) : -1.0, ls_.step);
      measures_->continue_after(ls_.t, ls_.dt_prev);
    } else {
      measures_->start_without_files(ls_.t, ls_.dt_prev);
    }
  } else if (files) {
    out_->start_new();
    measures_->start_new();
  }
  step0_ = ls_.step;
  loop_ = std::make_unique<TimeLoop>(cfg_, opt_, *solver_, *out_, *measures_, ls_, whole_.n_fluid(), *group_);
}

bool RunSession::advance() {
  ++passes_;
  return loop_->advance();
}

void RunSession::set_initial_fluid(const std::vector<double>* pos, const std::vector<double>* vel) {
  if (passes_ > 0 || opt_.resume || group_->size() > 1)
    throw std::logic_error("initial conditions can only be set on a new single-process run before its first step");
  const size_t n = whole_.n_fluid() * size_t(whole_.dim);
  if ((pos && pos->size() != n) || (vel && vel->size() != n))
    throw std::invalid_argument("initial conditions need dim values for each fluid particle");
  if (pos) {
    whole_.fluid_pos = *pos;
    whole_.fluid_rho.clear();
  }
  if (vel) whole_.fluid_vel = *vel;
  build();
}
bool RunSession::ended() const { return loop_->ended(); }
void RunSession::flush() { loop_->flush_measures(); }

void RunSession::checkpoint(const std::string& path) { loop_->checkpoint_to(path); }

RunResult RunSession::finish() {
  RunResult res = loop_->result();
  res.backend = solver_->backend();
  res.precision = solver_->precision();
  res.threads = setup_.threads;
  res.fluid = size_t(group_->sum((long long)solver_->n_fluid()));
  res.boundary = whole_.n_boundary();
  res.fluid_initial = whole_.n_fluid();
  res.particles_lost = ls_.lost;
  res.wall_total_s = since(t_start_);
  if (finished_) return res;
  finished_ = true;

  RunFacts facts;
  facts.steps_this_run = ls_.step - step0_;
  facts.frames = ls_.frames;
  facts.output_seconds = out_->seconds();
  facts.measure_seconds = measures_->seconds();
  facts.resumed = opt_.resume;
  facts.parallel = group_->report();
  if (group_->root()) {
    if (!opt_.out_dir.empty()) {
      try {
        write_run_json(opt_.out_dir, cfg_, setup_, *solver_, res, facts);
      } catch (const std::exception& e) {
        res.status = "failed";
        res.exit_code = kExitFailed;
        res.message += (res.message.empty() ? "" : "; ") + std::string("run.json could not be written: ") + e.what();
      }
    }
    print_run_summary(res, facts, opt_.out_dir, opt_.quiet);
  }
  return res;
}

}  // namespace gridsph
