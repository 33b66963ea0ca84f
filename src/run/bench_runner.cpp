#include "run/bench_runner.hpp"

#include "case/scheme_keys.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <stdexcept>

#include "case/builtin_cases.hpp"
#include "run/cpu_facts.hpp"
#include "case/case_limits.hpp"
#include "case/case_reader.hpp"
#include "case/particle_builder.hpp"
#include "particles/particle_exchange.hpp"

namespace gridsph {

namespace {

using Clock = std::chrono::steady_clock;

size_t count_particles(const CaseConfig& c, size_t* nf, size_t* nb) {
  const SolverSetup s = build_setup(c);
  *nf = s.n_fluid();
  *nb = s.n_boundary();
  return *nf + *nb;
}

// One mode's solver and its running totals.
struct Lane {
  std::unique_ptr<Solver> solver;
  double dt_prev = 0, dt_first = 0, t = 0, seconds = 0;
  int steps = 0;
  ExchangeTotals ex;  // the exchange's counters over this mode's timed steps only
};

void add_delta(ExchangeTotals& acc, const ExchangeTotals& a, const ExchangeTotals& b) {
  acc.steps += b.steps - a.steps;
  acc.migrated += b.migrated - a.migrated;
  acc.ghosts += b.ghosts - a.ghosts;
  acc.bytes_sent += b.bytes_sent - a.bytes_sent;
  acc.seconds += b.seconds - a.seconds;
}

RankFigures rank_figures(const Lane& l, int rank) {
  RankFigures f;
  f.rank = rank;
  f.n_fluid = l.solver->n_fluid();
  f.n_boundary = l.solver->n_boundary();
  f.steps = l.steps;
  f.seconds = l.seconds;
  f.exchange_seconds = l.ex.seconds;
  const double n = double(std::max<long long>(l.ex.steps, 1));
  f.ghosts_per_step = double(l.ex.ghosts) / n;
  f.migrated_per_step = double(l.ex.migrated) / n;
  f.bytes_sent_per_step = double(l.ex.bytes_sent) / n;
  return f;
}

void step(Lane& l, const CaseConfig& cfg) {
  const double dt_stable = l.solver->begin_step(l.dt_prev);
  const double dt = cfg.time.dt > 0 ? cfg.time.dt : dt_stable;
  if (l.dt_first == 0) l.dt_first = dt;
  if (!(dt > 1e-6 * l.dt_first) || !std::isfinite(dt))
    throw SolverError(fmt::format("{}: the time step collapsed to {:.3g} s (from {:.3g} s)", l.solver->precision(),
                                  dt, l.dt_first));
  l.solver->end_step(dt);
  l.dt_prev = dt;
  l.t += dt;
}

// The totals of a decomposed bench: the whole case's particles, the slowest rank's time and
// phases; on the root also each rank's figures.
void gather_ranks(RunGroup& group, const std::vector<Lane>& lanes, const SolverSetup& whole,
                  std::vector<BenchResult>& out) {
  const std::string decomposition = group.report().value("decomposition", std::string());  // collective
  std::vector<RankFigures> mine;
  for (const auto& l : lanes) mine.push_back(rank_figures(l, group.rank()));
  const auto all = gather_rank_figures(group, mine);
  using Op = RunGroup::Op;
  for (size_t m = 0; m < out.size(); ++m) {
    BenchResult& r = out[m];
    const std::vector<double> v = group.reduce(
        {double(r.n_fluid), r.seconds, r.phases.search, r.phases.density, r.phases.forces, r.phases.integrate},
        {Op::sum, Op::max, Op::max, Op::max, Op::max, Op::max});
    r.n_fluid = size_t(v[0]);
    r.n_boundary = whole.n_boundary();  // the ranks' held boundary overlaps in the halo
    r.seconds = v[1];
    r.phases.search = v[2];
    r.phases.density = v[3];
    r.phases.forces = v[4];
    r.phases.integrate = v[5];
    r.ranks_count = group.size();
    r.decomposition = decomposition;
    if (m < all.size()) {
      r.ranks = all[m];
      r.imbalance = imbalance_of(r.ranks);
    }
  }
}

}  // namespace

int default_bench_steps(double n) {
  if (n <= 3e5) return 100;
  return std::max(10, int(3e7 / n));  // 1e6: 30, 4e6: 10
}

int default_bench_warmup(double n) {
  if (n <= 3e5) return 20;
  return std::max(3, int(6e6 / n));  // 1e6: 6
}

ScaledCase scale_case_to_particles(const CaseLoader& load, double target, double tolerance) {
  if (!(target > 0) || !std::isfinite(target))
    throw std::invalid_argument(fmt::format("--particles must be a positive number (got {})", target));
  ScaledCase r;
  r.cfg = load({});
  size_t count = count_particles(r.cfg, &r.n_fluid, &r.n_boundary);
  r.builds = 1;
  for (int it = 0; it < 4; ++it) {
    if (std::abs(double(count) / target - 1.0) <= tolerance) break;
    const double dx_new = r.cfg.dx * std::pow(double(count) / target, 1.0 / r.cfg.dim);
    // Read again with the new dx, so it is validated (domain, memory) before any particle is
    // generated, exactly as if the user had given --set resolution.dx.
    const CaseConfig c = load({fmt::format("resolution.dx={:.17g}", dx_new)});
    size_t nf = 0, nb = 0;
    const size_t n = count_particles(c, &nf, &nb);
    ++r.builds;
    // Keep whichever lands nearer (the lattice counts jump, so a step can overshoot).
    if (std::abs(double(n) - target) < std::abs(double(count) - target) || it == 0) {
      r.cfg = c;
      count = n;
      r.n_fluid = nf;
      r.n_boundary = nb;
    } else {
      break;
    }
  }
  return r;
}

std::vector<BenchResult> run_bench(const CaseConfig& cfg, const BenchOptions& opt) {
  SingleProcess single;
  return run_bench(cfg, opt, single);
}

std::vector<BenchResult> run_bench(const CaseConfig& cfg_in, const BenchOptions& opt, RunGroup& group) {
  CaseConfig cfg = cfg_in;
  if (!opt.backend.empty()) cfg.run.backend = opt.backend;
  if (opt.threads >= 0) cfg.run.threads = opt.threads;
  if (opt.h_factor > 0) cfg.h_factor = opt.h_factor;
  std::vector<std::string> modes = opt.precisions;
  if (modes.empty()) modes.push_back(cfg.run.precision);
  for (const auto& m : modes) check_mode_represents_case(cfg, m);

  const SolverSetup whole = build_setup(cfg);
  // Once: a second local_setup would replace the exchange the solvers hold.
  const SolverSetup setup = group.local_setup(whole);
  ParticleExchange* exchange = group.exchange();
  // From the whole case, so that every rank takes the same number of steps.
  const double n_all = double(whole.n_fluid() + whole.n_boundary());
  const int steps = opt.steps >= 0 ? opt.steps : default_bench_steps(n_all);
  const int warmup = opt.warmup >= 0 ? opt.warmup : default_bench_warmup(n_all);

  std::vector<Lane> lanes(modes.size());
  for (size_t m = 0; m < modes.size(); ++m) {
    lanes[m].solver = make_solver(setup, cfg.run.backend, modes[m]);
    lanes[m].solver->attach_exchange(exchange);  // null for one process
  }

  for (auto& l : lanes) {
    for (int i = 0; i < warmup; ++i) step(l, cfg);
    l.solver->reset_times();
  }
  // Rounds of `chunk` steps per mode: about 10 rounds, so each mode sees the same drift in load
  // while a mode's particles stay in cache over its few steps.
  const int chunk = modes.size() > 1 ? std::max(1, steps / 10) : std::max(1, steps);
  int done = 0;
  while (done < steps) {
    const int k = std::min(chunk, steps - done);
    for (auto& l : lanes) {
      // All ranks start a mode's chunk together, so no rank's wait for the previous mode's last
      // step is counted in this one.
      group.barrier();
      const ExchangeTotals e0 = exchange ? exchange->totals() : ExchangeTotals{};
      const auto c0 = Clock::now();
      for (int i = 0; i < k; ++i) step(l, cfg);
      l.seconds += std::chrono::duration<double>(Clock::now() - c0).count();
      if (exchange) add_delta(l.ex, e0, exchange->totals());
      l.steps += k;
    }
    done += k;
  }

  std::vector<BenchResult> out;
  for (auto& l : lanes) {
    BenchResult r;
    r.case_name = cfg.name;
    r.scheme = scheme_summary(cfg.scheme);
    r.precision = l.solver->precision();
    r.backend = l.solver->backend();
    r.dim = cfg.dim;
    r.threads = setup.threads > 0 ? setup.threads : omp_get_max_threads();
    r.steps = l.steps;
    r.warmup = warmup;
    r.n_fluid = l.solver->n_fluid();
    r.n_boundary = l.solver->n_boundary();
    r.dx = cfg.dx;
    r.h = setup.physics.h;
    r.h_factor = cfg.h_factor;
    r.seconds = l.seconds;
    r.sim_time = l.t;
    r.phases = l.solver->times();
    r.bytes_per_particle = l.solver->bytes_per_particle();
    out.push_back(r);
  }
  if (group.size() > 1) gather_ranks(group, lanes, whole, out);
  return out;
}

nlohmann::json bench_json(const BenchResult& r) {
  nlohmann::json j;
  j["case"] = r.case_name;
  j["particles"] = r.particles();
  j["particles_fluid"] = r.n_fluid;
  j["particles_boundary"] = r.n_boundary;
  j["steps"] = r.steps;
  j["warmup"] = r.warmup;
  j["precision"] = r.precision;
  j["scheme"] = r.scheme;
  j["backend"] = r.backend;
  j["threads"] = r.threads;
  j["dim"] = r.dim;
  if (r.backend == "cpu") j["cpu"] = cpu_facts_json(cpu_facts());
  j["seconds"] = r.seconds;
  j["steps_per_s"] = r.steps_per_s();
  j["particle_steps_per_s"] = r.particle_steps_per_s();
  j["fluid_particle_steps_per_s"] = r.fluid_particle_steps_per_s();
  j["phase_seconds"] = {{"search", r.phases.search},
                        {"density", r.phases.density},
                        {"forces", r.phases.forces},
                        {"integrate", r.phases.integrate}};
  j["bytes_per_particle"] = r.bytes_per_particle;
  j["dx"] = r.dx;
  j["h"] = r.h;
  j["h_factor"] = r.h_factor;
  j["sim_time"] = r.sim_time;
  if (r.ranks_count > 1) {  // only under mpirun: a one-process bench's JSON is as it was
    j["ranks_count"] = r.ranks_count;
    j["decomposition"] = r.decomposition;
    j["fixed_decomposition"] = true;
    j["ranks"] = ranks_json(r.ranks);
    j["imbalance"] = imbalance_json(r.imbalance);
  }
  return j;
}

nlohmann::json bench_json_all(const std::vector<BenchResult>& rs) {
  if (rs.size() == 1) return bench_json(rs[0]);
  nlohmann::json j;
  if (rs.empty()) return j;
  const BenchResult& f = rs.front();
  j["case"] = f.case_name;
  j["particles"] = f.particles();
  j["particles_fluid"] = f.n_fluid;
  j["particles_boundary"] = f.n_boundary;
  j["steps"] = f.steps;
  j["warmup"] = f.warmup;
  j["precision"] = "all";
  j["backend"] = f.backend;
  j["threads"] = f.threads;
  j["dim"] = f.dim;
  if (f.backend == "cpu") j["cpu"] = cpu_facts_json(cpu_facts());
  j["dx"] = f.dx;
  j["h"] = f.h;
  j["h_factor"] = f.h_factor;
  if (f.ranks_count > 1) {  // each mode's "ranks" and "imbalance" are in its object
    j["ranks_count"] = f.ranks_count;
    j["decomposition"] = f.decomposition;
    j["fixed_decomposition"] = true;
  }
  j["modes"] = nlohmann::json::array();
  for (const auto& r : rs) j["modes"].push_back(bench_json(r));
  auto ratios = [&](const std::string& base) {
    nlohmann::json o = nlohmann::json::object();
    const auto it = std::find_if(rs.begin(), rs.end(), [&](const BenchResult& r) { return r.precision == base; });
    if (it == rs.end() || !(it->seconds > 0)) return o;
    for (const auto& r : rs) o[r.precision] = r.seconds / it->seconds;
    return o;
  };
  j["ratio_to_double"] = ratios("double");
  j["ratio_to_single"] = ratios("single");
  return j;
}

std::string format_bench(const BenchResult& r) {
  const double tot = r.phases.total();
  auto share = [&](double s) { return tot > 0 ? 100.0 * s / tot : 0.0; };
  std::string s;
  s += fmt::format("bench       {} ({}D), precision {}, backend {}, {} threads\n", r.case_name, r.dim, r.precision,
                   r.backend, r.threads);
  if (r.backend == "cpu") s += fmt::format("cpu         {}\n", format_cpu_facts(cpu_facts()));
  s += fmt::format("scheme      {}\n", r.scheme);
  s += fmt::format("particles   {} fluid + {} boundary = {}\n", r.n_fluid, r.n_boundary, r.particles());
  s += fmt::format("resolution  dx = {:.6g} m, h = {:.6g} m (h/dx = {:.4g})\n", r.dx, r.h, r.h_factor);
  s += fmt::format("steps       {} timed after {} warm-up, {:.4g} s simulated ({:.4g} s of wall time per simulated "
                   "second)\n",
                   r.steps, r.warmup, r.sim_time, r.sim_time > 0 ? r.seconds / r.sim_time : 0.0);
  s += fmt::format("time        {:.4f} s, {:.2f} steps/s\n", r.seconds, r.steps_per_s());
  s += fmt::format("throughput  {:.4g} particle-steps/s (all particles), {:.4g} (fluid only)\n",
                   r.particle_steps_per_s(), r.fluid_particle_steps_per_s());
  s += fmt::format("phases      search {:.4f} s ({:.1f}%), density {:.4f} s ({:.1f}%), forces {:.4f} s ({:.1f}%), "
                   "integrate {:.4f} s ({:.1f}%)\n",
                   r.phases.search, share(r.phases.search), r.phases.density, share(r.phases.density),
                   r.phases.forces, share(r.phases.forces), r.phases.integrate, share(r.phases.integrate));
  s += fmt::format("memory      {:.1f} bytes per particle, {:.1f} MiB\n", r.bytes_per_particle,
                   r.bytes_per_particle * double(r.particles()) / (1024.0 * 1024.0));
  if (r.ranks_count > 1) {
    s += fmt::format("ranks       {} processes, {}; fixed decomposition (no rebalancing while timed); totals over "
                     "all ranks, time and phases of the slowest rank\n",
                     r.ranks_count, r.decomposition);
    s += format_ranks(r.ranks, r.imbalance);
  }
  return s;
}

std::string format_ratios(const std::vector<BenchResult>& rs) {
  auto find = [&](const std::string& m) -> const BenchResult* {
    for (const auto& r : rs)
      if (r.precision == m) return &r;
    return nullptr;
  };
  const BenchResult* d = find("double");
  const BenchResult* f = find("single");
  std::string s = "mode     seconds   p-steps/s   time/double  time/single  bytes/particle\n";
  for (const auto& r : rs) {
    const std::string rd = d && d->seconds > 0 ? fmt::format("{:.3f}", r.seconds / d->seconds) : "-";
    const std::string rf = f && f->seconds > 0 ? fmt::format("{:.3f}", r.seconds / f->seconds) : "-";
    s += fmt::format("{:<8} {:>8.4f}  {:>10.4g}  {:>11}  {:>11}  {:>14.1f}\n", r.precision, r.seconds,
                     r.particle_steps_per_s(), rd, rf, r.bytes_per_particle);
  }
  return s;
}

}  // namespace gridsph
