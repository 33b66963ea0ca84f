// gridsph check CASE.toml: validate and show what would run, without running.
#include <fmt/format.h>

#include "case/particle_builder.hpp"
#include "commands.hpp"
#include "model/solver.hpp"
#include "run/make_solver.hpp"

namespace gridsph::app {

void add_check_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto* cmd = app.add_subcommand("check", "Validate a case and print what would run");
  cmd->add_option("case", *path, "Case file (TOML); omitted: the built-in 2D dam break");
  cmd->add_option("--set", *sets, "Override a case key (repeatable)");
  cmd->callback([path, sets] {
    const CaseConfig cfg = load_case(*path, *sets);
    const SolverSetup setup = build_setup(cfg);
    // The solver's own storage figure, from a solver built on the CPU for this case.
    const auto solver = make_solver(setup, "cpu", cfg.run.precision);
    const CaseSummary s = summarize(cfg, setup, solver->bytes_per_particle());
    fmt::print("case        {} ({})\n", cfg.name, cfg.source);
    fmt::print("dimension   {}D, precision {}, backend {}\n", cfg.dim, cfg.run.precision, cfg.run.backend);
    fmt::print("particles   {} fluid + {} boundary = {}\n", s.n_fluid, s.n_boundary, s.n_fluid + s.n_boundary);
    fmt::print("dx          {:.6g} m, h = {:.6g} m, cell = {:.6g} m, cells {} x {} x {}\n", cfg.dx, s.h,
               setup.cell_size, setup.ncell[0], setup.ncell[1], setup.ncell[2]);
    fmt::print("c0          {:.6g} m/s, B = {:.6g} Pa, mass = {:.6g}\n", s.c0, s.B, s.mass);
    fmt::print("dt          about {:.3g} s (Courant {}), about {:.0f} steps to t_end = {} s\n", s.dt_estimate,
               cfg.time.courant, s.steps_estimate, cfg.time.t_end);
    fmt::print("memory      about {:.1f} MiB\n", s.memory_bytes / (1024.0 * 1024.0));
    fmt::print("output      every {} s, a frame every {} outputs\n", cfg.time.output_interval, cfg.time.frame_every);
  });
}

}  // namespace gridsph::app
