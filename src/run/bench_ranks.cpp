#include "run/bench_ranks.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace gridsph {

namespace {

double max_over_mean(const std::vector<double>& v) {
  if (v.empty()) return 1;
  double sum = 0, hi = 0;
  for (double x : v) {
    sum += x;
    hi = std::max(hi, x);
  }
  return sum > 0 ? hi / (sum / double(v.size())) : 1;
}

nlohmann::json to_json(const RankFigures& f) {
  return {{"rank", f.rank},
          {"particles_fluid", f.n_fluid},
          {"particles_boundary", f.n_boundary},
          {"steps", f.steps},
          {"seconds", f.seconds},
          {"particle_steps_per_s", f.particle_steps_per_s()},
          {"halo_particles_per_step", f.ghosts_per_step},
          {"migrated_per_step", f.migrated_per_step},
          {"bytes_sent_per_step", f.bytes_sent_per_step},
          {"exchange_seconds", f.exchange_seconds},
          {"exchange_share", f.exchange_share()}};
}

RankFigures from_json(const nlohmann::json& j) {
  RankFigures f;
  f.rank = j.at("rank").get<int>();
  f.n_fluid = j.at("particles_fluid").get<size_t>();
  f.n_boundary = j.at("particles_boundary").get<size_t>();
  f.steps = j.at("steps").get<int>();
  f.seconds = j.at("seconds").get<double>();
  f.ghosts_per_step = j.at("halo_particles_per_step").get<double>();
  f.migrated_per_step = j.at("migrated_per_step").get<double>();
  f.bytes_sent_per_step = j.at("bytes_sent_per_step").get<double>();
  f.exchange_seconds = j.at("exchange_seconds").get<double>();
  return f;
}

}  // namespace

BenchImbalance imbalance_of(const std::vector<RankFigures>& ranks) {
  std::vector<double> fluid, step, compute;
  for (const auto& f : ranks) {
    fluid.push_back(double(f.n_fluid));
    step.push_back(f.seconds);
    compute.push_back(f.compute_seconds());
  }
  return {max_over_mean(fluid), max_over_mean(step), max_over_mean(compute)};
}

std::vector<std::vector<RankFigures>> gather_rank_figures(RunGroup& group, const std::vector<RankFigures>& mine) {
  // One JSON array per rank (its modes): a few hundred bytes, gathered once after the timing.
  nlohmann::json a = nlohmann::json::array();
  for (const auto& f : mine) a.push_back(to_json(f));
  const std::vector<std::string> all = group.gather(a.dump());
  std::vector<std::vector<RankFigures>> out;
  if (all.empty()) return out;
  out.resize(mine.size());
  for (const auto& s : all) {
    const auto j = nlohmann::json::parse(s);
    for (size_t m = 0; m < out.size() && m < j.size(); ++m) out[m].push_back(from_json(j[m]));
  }
  return out;
}

nlohmann::json ranks_json(const std::vector<RankFigures>& ranks) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& f : ranks) a.push_back(to_json(f));
  return a;
}

nlohmann::json imbalance_json(const BenchImbalance& b) {
  return {{"fluid", b.fluid}, {"step_time", b.step_time}, {"compute_time", b.compute_time}};
}

std::string format_ranks(const std::vector<RankFigures>& ranks, const BenchImbalance& b) {
  std::string s = "rank   fluid  boundary  halo/step  migr/step  bytes/step  p-steps/s   seconds  exchange  share\n";
  for (const auto& f : ranks)
    s += fmt::format("{:>4} {:>7} {:>9} {:>10.0f} {:>10.1f} {:>11.0f} {:>10.4g} {:>9.4f} {:>8.4f}s {:>5.1f}%\n", f.rank,
                     f.n_fluid, f.n_boundary, f.ghosts_per_step, f.migrated_per_step, f.bytes_sent_per_step,
                     f.particle_steps_per_s(), f.seconds, f.exchange_seconds, 100.0 * f.exchange_share());
  s += fmt::format("imbalance   max/mean: fluid particles {:.3f}, step time {:.3f}, compute time (step less "
                   "exchange) {:.3f}\n",
                   b.fluid, b.step_time, b.compute_time);
  return s;
}

}  // namespace gridsph
