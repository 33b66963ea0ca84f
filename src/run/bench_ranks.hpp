#pragma once
// `mpirun -np N gridsph bench`: each rank's figures of one mode (its particles, time, halo and
// exchange counters over the timed steps), gathered on the root, and the table and JSON of
// them. Kept apart from bench_runner so that the one-process bench reads as before.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/run_group.hpp"

namespace gridsph {

struct RankFigures {
  int rank = 0;
  size_t n_fluid = 0;      // the rank's own fluid particles after the timed steps
  size_t n_boundary = 0;   // the boundary particles its solver holds (its block and halo)
  int steps = 0;
  double seconds = 0;           // wall time of its timed steps
  double exchange_seconds = 0;  // of which in the exchange (waiting for neighbours included)
  double ghosts_per_step = 0, migrated_per_step = 0, bytes_sent_per_step = 0;

  size_t particles() const { return n_fluid + n_boundary; }
  // Over the rank's own particles (fluid and held boundary, not its ghosts).
  double particle_steps_per_s() const { return seconds > 0 ? steps / seconds * double(particles()) : 0; }
  double exchange_share() const { return seconds > 0 ? exchange_seconds / seconds : 0; }
  // The step time less the exchange: what the rank computed, without waiting.
  double compute_seconds() const { return seconds - exchange_seconds; }
};

// max / mean over the ranks: of the fluid particles, of the timed step time, and of that time
// less the exchange (the step time itself is levelled by the exchange's waits, compute is not).
struct BenchImbalance {
  double fluid = 1, step_time = 1, compute_time = 1;
};
BenchImbalance imbalance_of(const std::vector<RankFigures>& ranks);

// Collective: every rank passes its figures of each mode (the same modes everywhere); the root
// gets them per mode in rank order, the other ranks an empty vector.
std::vector<std::vector<RankFigures>> gather_rank_figures(RunGroup& group, const std::vector<RankFigures>& mine);

nlohmann::json ranks_json(const std::vector<RankFigures>& ranks);
nlohmann::json imbalance_json(const BenchImbalance& b);
// The per-rank table and the imbalance line of the human-readable output.
std::string format_ranks(const std::vector<RankFigures>& ranks, const BenchImbalance& b);

}  // namespace gridsph
