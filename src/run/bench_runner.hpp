#pragma once
// `gridsph bench`: time the solver's steps on a case scaled to a requested particle count.
// The case's geometry is kept and only resolution.dx changes (h = h_factor * dx follows); the
// run takes W warm-up steps and then times K steps with the adaptive dt, per phase from
// Solver::times() (reset after the warm-up). Nothing is written to disk.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "case/case_reader.hpp"
#include "model/case_config.hpp"
#include "model/run_group.hpp"
#include "model/solver.hpp"
#include "run/bench_ranks.hpp"
#include "run/make_solver.hpp"

namespace gridsph {

struct BenchOptions {
  double particles = 0;                // target fluid + boundary count; <= 0: the case as it is
  std::vector<std::string> precisions; // modes to run; more than one: interleaved in one process
  std::string backend;                 // empty: the case's run.backend
  int threads = -1;                    // < 0: the case's run.threads (0: OpenMP default)
  int steps = -1;                      // timed steps; < 0: default_bench_steps(n)
  int warmup = -1;                     // warm-up steps; < 0: default_bench_warmup(n)
  double h_factor = 0;                 // > 0: overrides resolution.h_factor
  double tolerance = 0.03;             // relative distance to `particles` the dx search stops at
};

// Default K and W: 100 and 20 up to 3e5 particles, fewer above (at least 10 and 3).
int default_bench_steps(double n_particles);
int default_bench_warmup(double n_particles);

// Result of the dx search: the case at the new dx and the particle count it gives.
struct ScaledCase {
  CaseConfig cfg;
  size_t n_fluid = 0, n_boundary = 0;
  int builds = 0;  // build_setup calls the search made
};

// Scales the case's dx so that fluid + boundary is within `tolerance` of `target` (dx_new = dx *
// (count / target)^(1/dim), repeated up to 4 times), each try read through `load` with the extra
// override resolution.dx. The geometry is unchanged.
ScaledCase scale_case_to_particles(const CaseLoader& load, double target, double tolerance = 0.03);

struct BenchResult {
  std::string case_name, precision, backend;
  std::string scheme;  // scheme_summary() of the case's [scheme]
  int dim = 0, threads = 0, steps = 0, warmup = 0;
  size_t n_fluid = 0, n_boundary = 0;
  double dx = 0, h = 0, h_factor = 0;
  double seconds = 0;     // wall time of the K timed steps
  double sim_time = 0;    // simulated time the K steps covered [s]
  PhaseTimes phases;      // per phase over the K steps
  double bytes_per_particle = 0;
  // Under mpirun (ranks_count > 1): the counts above are the whole case's, `seconds` and the
  // phases the slowest rank's, so the throughput is global particles x steps / that time. The
  // per-rank figures and the imbalance are filled on the root only.
  int ranks_count = 1;
  std::string decomposition;
  std::vector<RankFigures> ranks;
  BenchImbalance imbalance;

  size_t particles() const { return n_fluid + n_boundary; }
  double steps_per_s() const { return seconds > 0 ? steps / seconds : 0; }
  // Counted over all particles, fluid and boundary, as DualSPHysics counts them.
  double particle_steps_per_s() const { return steps_per_s() * double(particles()); }
  double fluid_particle_steps_per_s() const { return steps_per_s() * double(n_fluid); }
};

// Runs every mode of opt.precisions on cfg (already scaled). With several modes all solvers are
// built first, warmed up one after the other, and the timed steps are interleaved in rounds of
// a few steps per mode, so that the machine's load drifts over all modes alike.
// Throws SolverError if a run fails, BackendUnavailable / std::invalid_argument as make_solver.
std::vector<BenchResult> run_bench(const CaseConfig& cfg, const BenchOptions& opt);
// The same on the processes of `group` (collective): each rank builds its share once
// (group.local_setup), every mode's solver uses the group's one exchange, and the decomposition
// stays fixed while timed (no rebalancing), so all modes time the same blocks.
std::vector<BenchResult> run_bench(const CaseConfig& cfg, const BenchOptions& opt, RunGroup& group);

// One result as the JSON object of `gridsph bench --json`.
nlohmann::json bench_json(const BenchResult& r);
// Several modes of one run: the common keys, "modes" (one bench_json each), and the time ratios
// "ratio_to_double" / "ratio_to_single" (mode seconds / that mode's seconds).
nlohmann::json bench_json_all(const std::vector<BenchResult>& rs);

// The human-readable block of one result, and the ratio table of several.
std::string format_bench(const BenchResult& r);
std::string format_ratios(const std::vector<BenchResult>& rs);

}  // namespace gridsph
