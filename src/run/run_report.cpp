#include "run/run_report.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "case/scheme_keys.hpp"
#include "io/atomic_file.hpp"
#include "run/cpu_facts.hpp"

namespace gridsph {

void write_run_json(const std::string& dir, const CaseConfig& cfg, const SolverSetup& setup, const Solver& solver,
                    const RunResult& res, const RunFacts& facts) {
  const PhaseTimes pt = solver.times();
  nlohmann::json j;
  j["program"] = "gridsph";
  j["version"] = GRIDSPH_VERSION;
  j["case"] = {{"name", cfg.name}, {"source", cfg.source}, {"dimension", cfg.dim},
               {"origin", {cfg.origin[0], cfg.origin[1], cfg.origin[2]}}};
  j["precision"] = res.precision;
  j["scheme"] = scheme_summary(cfg.scheme);
  j["backend"] = res.backend;
  j["threads"] = res.threads;
  if (res.backend == "cpu") j["cpu"] = cpu_facts_json(cpu_facts());
  j["parallel"] = facts.parallel;
  j["particles"] = {{"fluid", res.fluid}, {"boundary", res.boundary}, {"fluid_initial", res.fluid_initial}};
  j["h"] = setup.physics.h;
  j["c0"] = setup.physics.c0;
  j["mass"] = setup.physics.mass;
  j["steps"] = res.steps;
  j["steps_this_run"] = facts.steps_this_run;
  j["resumed"] = facts.resumed;
  j["t_end"] = cfg.time.t_end;
  j["simulated_time"] = res.t;
  j["frames"] = facts.frames;
  j["wall_time_s"] = {{"total", res.wall_total_s},
                      {"loop", res.wall_loop_s},
                      {"solver", pt.total()},
                      {"neighbour_search", pt.search},
                      {"density", pt.density},
                      {"forces", pt.forces},
                      {"integrate", pt.integrate},
                      {"output", facts.output_seconds}, {"measure", facts.measure_seconds}};
  j["particle_steps_per_s"] = res.particle_steps_per_s;
  j["fluid_particle_steps_per_s"] =
      res.wall_loop_s > 0 ? double(facts.steps_this_run) * double(res.fluid) / res.wall_loop_s : 0;
  j["bytes_per_particle"] = solver.bytes_per_particle();
  j["particles_lost"] = res.particles_lost;
  j["max_lost_fraction"] = cfg.run.max_lost_fraction;
  j["status"] = res.status;
  j["exit_code"] = res.exit_code;
  j["message"] = res.message;
  write_file_atomic((std::filesystem::path(dir) / "run.json").string(), j.dump(2) + "\n");
}

void print_run_summary(const RunResult& res, const RunFacts& facts, const std::string& dir, bool quiet) {
  if (quiet && res.exit_code == kExitCompleted) return;
  if (res.exit_code == kExitCompleted)
    fmt::print(stderr, "gridsph: completed {} steps to t = {:.6g} s in {:.2f} s ({:.3g} particle-steps/s){}; output in {}\n",
               facts.steps_this_run, res.t, res.wall_loop_s, res.particle_steps_per_s,
               res.particles_lost > 0 ? fmt::format(", {} particles removed (lost_particles.csv)", res.particles_lost)
                                      : std::string(),
               dir);
  else
    fmt::print(stderr, "gridsph: {}: {}\n", res.status, res.message);
}

}  // namespace gridsph
