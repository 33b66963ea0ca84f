#include "run/precision_error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>

#include "case/particle_builder.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_writer.hpp"
#include "measure/compare_metrics.hpp"
#include "model/snapshot.hpp"
#include "run/make_solver.hpp"

namespace fs = std::filesystem;

namespace gridsph {
namespace {

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{}", v);
}

// A solver of the lockstep and the origin its case was translated to (the shift perturbation
// moves the whole case; distances are taken in the case frame).
struct Member {
  std::string name;
  std::unique_ptr<Solver> solver;
  double shift[3] = {0, 0, 0};
};

constexpr double kFirstStepMargin = 0.9;

}  // namespace

double precision_error_dt(const CaseConfig& cfg, double requested, std::string* source) {
  if (requested > 0) {
    if (source) *source = "--precision-dt";
    return requested;
  }
  if (cfg.time.dt > 0) {
    if (source) *source = "time.dt";
    return cfg.time.dt;
  }
  if (source) *source = "0.9 x double's stable step at t = 0";
  return 0;  // decided on the first step
}

void summarize_precision_error(PrecisionErrorResult& r) {
  const long long half = r.steps / 2;
  r.fit_t0 = double(half) * r.dt;
  for (auto& s : r.series) {
    s.rms_end = s.rms_dx.empty() ? NAN : s.rms_dx.back();
    std::vector<double> t, y;
    for (size_t i = 0; i < s.rms_dx.size() && i < r.step.size(); ++i)
      if (r.step[i] >= half && r.step[i] > 0) t.push_back(r.t[i]), y.push_back(s.rms_dx[i]);
    s.rate_per_s = exponential_rate(t, y);
    s.growth_second_half = !y.empty() && y.front() > 0 ? y.back() / y.front() : NAN;
  }
}

PrecisionErrorResult run_precision_error(const CaseConfig& cfg, const PrecisionErrorOptions& opt) {
  PrecisionErrorResult r;
  r.dt = precision_error_dt(cfg, opt.dt, &r.dt_source);
  if (opt.steps <= 0) return r;
  r.dt_stable_min = std::numeric_limits<double>::infinity();
  const long long every = opt.sample_every > 0 ? opt.sample_every : std::max<long long>(1, opt.steps / 200);

  const SolverSetup setup = build_setup(cfg);
  Member ref{"double", make_solver(setup, cfg.run.backend, "double")};
  std::vector<Member> members;
  for (const auto& m : opt.modes) members.push_back({m, make_solver(setup, cfg.run.backend, m)});
  if (opt.floor) {
    const CaseConfig fc = perturbed_case(cfg, *opt.floor);
    SolverSetup fs_setup = build_setup(fc);
    perturb_setup(fs_setup, *opt.floor);
    Member f{"floor", make_solver(fs_setup, cfg.run.backend, "double")};
    for (int d = 0; d < 3; ++d) f.shift[d] = fc.origin[size_t(d)] - cfg.origin[size_t(d)];
    members.push_back(std::move(f));
  }
  for (const auto& m : members) r.series.push_back({m.name, {}, 0, 0, 0});

  Snapshot s_ref, s_m;
  auto sample = [&](long long step) {
    r.step.push_back(step);
    r.t.push_back(double(step) * r.dt);  // step 0 is sampled before dt is known: t = 0 either way
    ref.solver->snapshot(s_ref);
    for (size_t k = 0; k < members.size(); ++k) {
      members[k].solver->snapshot(s_m);
      for (size_t i = 0; i < s_m.size(); ++i)
        for (int d = 0; d < 3; ++d) s_m.pos[3 * i + size_t(d)] -= members[k].shift[d];
      size_t unmatched = 0;
      r.series[k].rms_dx.push_back(rms_distance_by_id(s_m, s_ref, cfg.dx, &unmatched));
      r.series[k].unmatched_end = unmatched;
    }
  };

  sample(0);
  double dt_prev = 0;
  for (long long step = 1; step <= opt.steps; ++step) {
    if (opt.stop && opt.stop()) {
      r.interrupted = true;
      break;
    }
    const double dt_stable = ref.solver->begin_step(dt_prev);
    ref.solver->take_lost();
    if (r.dt <= 0) r.dt = kFirstStepMargin * dt_stable;
    r.dt_stable_min = std::min(r.dt_stable_min, dt_stable);
    if (r.dt > dt_stable && r.dt_exceeds_stable_step < 0) r.dt_exceeds_stable_step = step;
    for (auto& m : members) {
      m.solver->begin_step(dt_prev);
      m.solver->take_lost();
    }
    ref.solver->end_step(r.dt);
    for (auto& m : members) m.solver->end_step(r.dt);
    dt_prev = r.dt;
    r.steps = step;
    if (step % every == 0 || step == opt.steps) sample(step);
  }
  if (r.interrupted && (r.step.empty() || r.step.back() != r.steps)) sample(r.steps);
  summarize_precision_error(r);
  return r;
}

void write_precision_error(const std::string& dir, const PrecisionErrorResult& r) {
  std::string s = "step,t";
  for (const auto& se : r.series) s.append(",rms_dx_").append(se.name);
  s += "\n";
  for (size_t i = 0; i < r.step.size(); ++i) {
    s += fmt::format("{},{}", r.step[i], num(r.t[i]));
    for (const auto& se : r.series) s.append(",").append(num(i < se.rms_dx.size() ? se.rms_dx[i] : NAN));
    s += "\n";
  }
  write_file_atomic((fs::path(dir) / "precision_error.csv").string(), s);
  nlohmann::json j;
  j["steps"] = r.steps;
  j["dt"] = r.dt;
  j["dt_source"] = r.dt_source;
  j["interrupted"] = r.interrupted;
  j["dt_exceeds_stable_step"] = r.dt_exceeds_stable_step;
  j["dt_stable_min"] = std::isfinite(r.dt_stable_min) ? nlohmann::json(r.dt_stable_min) : nlohmann::json(nullptr);
  j["fit_t0"] = r.fit_t0;
  j["series"] = nlohmann::json::array();
  for (const auto& se : r.series) {
    nlohmann::json e;
    e["name"] = se.name;
    e["rms_dx_end"] = std::isfinite(se.rms_end) ? nlohmann::json(se.rms_end) : nlohmann::json(nullptr);
    e["rate_per_s"] = std::isfinite(se.rate_per_s) ? nlohmann::json(se.rate_per_s) : nlohmann::json(nullptr);
    e["unmatched_end"] = se.unmatched_end;
    j["series"].push_back(e);
  }
  write_file_atomic((fs::path(dir) / "precision_error.json").string(), j.dump(2) + "\n");
}

PrecisionErrorResult read_precision_error(const std::string& dir) {
  const std::string jpath = (fs::path(dir) / "precision_error.json").string();
  std::ifstream in(jpath);
  if (!in) throw std::runtime_error(jpath + ": cannot be read");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(jpath + ": " + e.what());
  }
  PrecisionErrorResult r;
  try {
    r.steps = j.at("steps").get<long long>();
    r.dt = j.at("dt").get<double>();
    r.dt_source = j.at("dt_source").get<std::string>();
    r.interrupted = j.at("interrupted").get<bool>();
    r.dt_exceeds_stable_step = j.at("dt_exceeds_stable_step").get<long long>();
    r.dt_stable_min = j.at("dt_stable_min").is_null() ? NAN : j.at("dt_stable_min").get<double>();
    for (const auto& e : j.at("series")) {
      PrecisionErrorSeries se;
      se.name = e.at("name").get<std::string>();
      se.unmatched_end = e.at("unmatched_end").get<size_t>();
      r.series.push_back(se);
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(jpath + ": " + e.what());
  }
  const std::string cpath = (fs::path(dir) / "precision_error.csv").string();
  const CsvTable t = read_csv(cpath);
  if (t.header.size() != 2 + r.series.size())
    throw std::runtime_error(cpath + ": its columns do not match precision_error.json");
  for (const auto& row : t.rows) {
    if (row.size() != t.header.size()) throw std::runtime_error(cpath + ": a row is incomplete");
    r.step.push_back((long long)row[0]);
    r.t.push_back(row[1]);
    for (size_t k = 0; k < r.series.size(); ++k) r.series[k].rms_dx.push_back(row[2 + k]);
  }
  summarize_precision_error(r);
  return r;
}

}  // namespace gridsph
