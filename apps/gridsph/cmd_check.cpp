// gridsph check CASE.toml: validate and show what would run, without running.
#include <string>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "case/geometry_parts.hpp"
#include "case/particle_builder.hpp"
#include "io/vtk_writer.hpp"
#include "commands.hpp"
#include "measure/measures.hpp"
#include "parallel.hpp"
#include "option_checks.hpp"
#include "mpi/decomposition_plan.hpp"
#include "model/solver.hpp"
#include "run/make_solver.hpp"

namespace gridsph::app {

namespace {

// The blocks, and per rank the owned cells and the particles it starts with. The halo fluid are
// the ghosts the rank receives each step (at the start); the imbalance is max / mean of the fluid
// particles per rank, the work measure the run's load balancing uses.
void print_decomposition(const SolverSetup& setup, int ranks) {
  const Decomposition dec = [&] {
    try {
      return initial_decomposition(setup, ranks);
    } catch (const std::invalid_argument& e) {
      bad_option("--ranks", fmt::format("{}", ranks), e.what());
    }
  }();
  const auto shares = plan_shares(setup, dec);
  fmt::print("ranks       {}: {}\n", ranks, dec.describe());
  const char* axes[] = {"x", "x, y", "x, y, z"};
  fmt::print("  {:<5} {:<24} {:>10} {:>11} {:>10}\n", "rank", fmt::format("owned cells ({})", axes[setup.dim - 1]),
             "fluid", "halo fluid", "boundary");
  std::vector<double> work;
  int64_t halo = 0;
  constexpr int kShown = 24;  // a long table shows its first and last rows
  for (const RankShare& s : shares) {
    work.push_back(double(s.fluid));
    halo += s.halo_fluid;
    const bool shown = ranks <= kShown || s.rank < kShown - 4 || s.rank >= ranks - 4;
    if (!shown) {
      if (s.rank == kShown - 4) fmt::print("  ... {} more ranks\n", ranks - kShown);
      continue;
    }
    std::string cells;
    for (int d = 0; d < setup.dim; ++d) cells += fmt::format("{}{}..{}", d ? " x " : "", s.own_lo[d], s.own_hi[d]);
    fmt::print("  {:<5} {:<24} {:>10} {:>11} {:>10}\n", s.rank, cells, s.fluid, s.halo_fluid, s.boundary);
  }
  const auto [lo, hi] = std::minmax_element(work.begin(), work.end());
  fmt::print("fluid       {:.0f} to {:.0f} particles per rank\n", *lo, *hi);
  fmt::print("imbalance   {:.3f} (max / mean fluid particles per rank; the run rebalances above 1.1)\n",
             imbalance(work));
  fmt::print("halo        {} ghost particles a step at the start ({:.1f} % of the fluid)\n", halo,
             setup.n_fluid() ? 100.0 * double(halo) / double(setup.n_fluid()) : 0.0);
}

// Wall particle i of the setup as point k of a VTP: its position, its normal (the vector to the
// nearest point of its wall's face) and the normal's unit vector; returns the normal's length.
double put_wall_particle(const SolverSetup& s, size_t i, size_t k, std::vector<double>& pos, PointArray& normal,
                         PointArray& unit) {
  const int D = s.dim;
  double nn = 0;
  for (int d = 0; d < D; ++d) {
    pos[3 * k + d] = s.boundary_pos[i * D + d];
    const double v = s.boundary_normal.empty() ? 0.0 : s.boundary_normal[i * D + d];
    normal.values[3 * k + d] = v;
    nn += v * v;
  }
  const double len = std::sqrt(nn);
  for (int d = 0; d < D; ++d) unit.values[3 * k + d] = nn > 0 ? normal.values[3 * k + d] / len : 0.0;
  return len;
}

// The wall particles with their normals (the vector to the nearest point of the wall's face,
// mDBC's ghost node at x + 2 normal; its unit vector; the distance) for ParaView: Glyph by
// "unit_normal" to see them.
void write_normals(const std::string& path, const SolverSetup& s) {
  const size_t m = s.n_boundary();
  std::vector<double> pos(3 * m, 0.0);
  PointArray normal{"normal", 3, std::vector<double>(3 * m, 0.0)}, unit{"unit_normal", 3, std::vector<double>(3 * m, 0.0)},
      dist{"distance", 1, std::vector<double>(m, 0.0)};
  for (size_t i = 0; i < m; ++i) dist.values[i] = put_wall_particle(s, i, i, pos, normal, unit);
  try {
    write_points_vtp(path, pos, {normal, unit, dist});
  } catch (const std::exception& e) {
    bad_option("--normals", path, e.what());
  }
  fmt::print("normals     {} wall particles -> {}\n", m, path);
}

// Each [[geometry]] part: what it made, its particles' volume (n dx^3) against the mesh's own.
// For a fluid part the two agree to the lattice's resolution of the surface; a wall's
// particles fill only its layers, a void's are the particles it removed.
void print_parts(const std::vector<GeometryPartReport>& parts) {
  if (parts.empty()) return;
  fmt::print("geometry    {} part{}:\n", parts.size(), parts.size() == 1 ? "" : "s");
  fmt::print("  {:<16} {:<6} {:>10} {:>11} {:>13} {:>13} {:>9} {:>8} {:>9}\n", "name", "role", "triangles",
             "particles", "particle m^3", "mesh m^3", "fill/mesh", "seconds", "peak MiB");
  for (const GeometryPartReport& p : parts) {
    const std::string ratio = p.role == "fluid" && p.mesh_volume > 0
                                  ? fmt::format("{:+.3f} %", 100.0 * (p.particle_volume / p.mesh_volume - 1))
                                  : std::string("-");
    fmt::print("  {:<16} {:<6} {:>10} {:>11} {:>13.6g} {:>13.6g} {:>9} {:>8.3f} {:>9.0f}\n", p.name, p.role,
               p.triangles, p.particles, p.particle_volume, p.mesh_volume, ratio, p.seconds, p.peak_mib);
  }
  // Zero-area triangles are never crossed by a lattice row: harmless, but a sign of a mesh
  // exported carelessly, worth a look before trusting its volume.
  for (const GeometryPartReport& p : parts)
    if (p.degenerate_triangles)
      fmt::print("  {}: {} of its {} triangles have zero area (ignored)\n", p.name, p.degenerate_triangles, p.triangles);
}

// Every particle of the case for ParaView: "type" 0 fluid, 1 wall; the walls' "normal" (the
// vector to the surface, mDBC's) and its unit vector, zero for the fluid.
void write_preview(const std::string& path, const SolverSetup& s) {
  const int D = s.dim;
  const size_t nf = s.n_fluid(), nb = s.n_boundary(), n = nf + nb;
  std::vector<double> pos(3 * n, 0.0);
  PointArray type{"type", 1, std::vector<double>(n, 0.0)}, normal{"normal", 3, std::vector<double>(3 * n, 0.0)},
      unit{"unit_normal", 3, std::vector<double>(3 * n, 0.0)};
  for (size_t i = 0; i < nf; ++i)
    for (int d = 0; d < D; ++d) pos[3 * i + d] = s.fluid_pos[i * D + d];
  for (size_t i = 0; i < nb; ++i) {
    type.values[nf + i] = 1;
    put_wall_particle(s, i, nf + i, pos, normal, unit);
  }
  try {
    write_points_vtp(path, pos, {type, normal, unit});
  } catch (const std::exception& e) {
    bad_option("--preview", path, e.what());
  }
  fmt::print("preview     {} fluid + {} wall particles -> {}\n", nf, nb, path);
}

}  // namespace

void add_check_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto* cmd = app.add_subcommand("check", "Validate a case and print what would run");
  cmd->add_option("case", *path, "Case file (TOML); omitted: the built-in 2D dam break");
  cmd->add_option("--set", *sets, "Override a case key (repeatable)");
  auto ranks = std::make_shared<std::optional<long long>>();
  cmd->add_option("--ranks", *ranks,
                  "Also print the decomposition a run on this many MPI processes would start with "
                  "(mpirun -np N gridsph run)");
  auto normals = std::make_shared<std::string>();
  cmd->add_option("--normals", *normals,
                  "Write the wall particles' normals (mDBC's, from the geometry) to this .vtp for ParaView");
  auto preview = std::make_shared<std::string>();
  cmd->add_option("--preview", *preview,
                  "Write every particle (type 0 fluid, 1 wall) with the walls' normals to this .vtp for ParaView");
  cmd->callback([path, sets, ranks, normals, preview] {
    refuse_under_mpirun("check");
    check_at_least("--ranks", *ranks, 1);
    const CaseConfig cfg = load_case(*path, *sets);
    std::vector<GeometryPartReport> parts;
    const SolverSetup setup = build_setup(cfg, &parts);
    // The solver's own storage figure, from a solver built on the CPU for this case.
    const auto solver = make_solver(setup, "cpu", cfg.run.precision);
    const CaseSummary s = summarize(cfg, setup, solver->bytes_per_particle());
    fmt::print("case        {} ({})\n", cfg.name, cfg.source);
    fmt::print("dimension   {}D, precision {}, backend {}\n", cfg.dim, cfg.run.precision, cfg.run.backend);
    fmt::print("particles   {} fluid + {} boundary = {}\n", s.n_fluid, s.n_boundary, s.n_fluid + s.n_boundary);
    fmt::print("dx          {:.6g} m, h = {:.6g} m, cell = {:.6g} m, cells {} x {} x {}\n", cfg.dx, s.h,
               setup.cell_size, setup.ncell[0], setup.ncell[1], setup.ncell[2]);
    std::string periodic;
    for (int d = 0; d < cfg.dim; ++d)
      if (setup.period[d]) periodic += fmt::format("{}{} ({} cells)", periodic.empty() ? "" : ", ", "xyz"[d], setup.period[d]);
    if (!periodic.empty()) fmt::print("periodic    {}: images of the other end in a halo cell beyond each end\n", periodic);
    fmt::print("c0          {:.6g} m/s, B = {:.6g} Pa, mass = {:.6g}\n", s.c0, s.B, s.mass);
    fmt::print("dt          about {:.3g} s (Courant {}), about {:.0f} steps to t_end = {} s\n", s.dt_estimate,
               cfg.time.courant, s.steps_estimate, cfg.time.t_end);
    fmt::print("memory      about {:.1f} MiB\n", s.memory_bytes / (1024.0 * 1024.0));
    fmt::print("output      every {} s, a frame every {} outputs\n", cfg.time.output_interval, cfg.time.frame_every);
    const std::vector<CompiledMeasure> measures = compile_measures(cfg, setup);  // a force's empty box: exit 2
    for (const CompiledMeasure& m : measures) {
      const char* kind[] = {"point", "elevation", "flow", "force"};
      const std::string rate = m.common.every.steps > 0 ? fmt::format("every {} steps", m.common.every.steps)
                                                        : fmt::format("every {} s", m.common.every.seconds);
      fmt::print("measure     {} ({}, {}): measure/{}.csv, {} columns\n", m.common.name, kind[m.kind], rate,
                 m.common.name, m.columns.size());
    }
    print_parts(parts);
    if (*ranks) print_decomposition(setup, int(**ranks));
    if (!normals->empty()) write_normals(*normals, setup);
    if (!preview->empty()) write_preview(*preview, setup);
  });
}

}  // namespace gridsph::app
