// write_case_toml: the resolved case, every value explicit, so a run's output folder records
// exactly what was simulated (defaults and --set overrides included).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "case/case_reader.hpp"
#include "case/measure_reader.hpp"
#include "case/scheme_keys.hpp"
#include "case/toml_context.hpp"

namespace gridsph {

namespace {

// fmt's "{}" prints the shortest text that reads back to the same double ("0.1", "1e-05"),
// which is also valid TOML (an integral value such as "1000" is read back as a number too).
std::string num(double v) { return fmt::format("{}", v); }

std::string vec(const Vec3d& v, int dim) {
  std::string s = "[";
  for (int d = 0; d < dim; ++d) s += (d ? ", " : "") + num(v[d]);
  return s + "]";
}

std::string boolean(bool b) { return b ? "true" : "false"; }

}  // namespace

std::string write_case_toml(const CaseConfig& c) {
  const int D = c.dim;
  std::string s = "# Effective case (defaults and overrides resolved), written by gridsph.\n";
  s += fmt::format("\n[case]\nname = {}\ndimension = {}\norigin = {}\n", toml_quote(c.name), D, vec(c.origin, D));
  s += fmt::format("\n[domain]\nmin = {}\nmax = {}\n", vec(c.domain.min, D), vec(c.domain.max, D));
  if (c.periodic[0] || c.periodic[1] || c.periodic[2]) {
    s += "periodic = [";
    for (int d = 0; d < D; ++d) s += fmt::format("{}{}", d ? ", " : "", boolean(c.periodic[size_t(d)]));
    s += "]\n";
  }
  s += fmt::format("\n[resolution]\ndx = {}\nh_factor = {}\n", num(c.dx), num(c.h_factor));
  for (const Box& b : c.fluid) s += fmt::format("\n[[fluid]]\nmin = {}\nmax = {}\n", vec(b.min, D), vec(b.max, D));
  if (c.tank)
    s += fmt::format("\n[tank]\nmin = {}\nmax = {}\nlayers = {}\nopen_top = {}\n", vec(c.tank->inner.min, D),
                     vec(c.tank->inner.max, D), c.tank->layers, boolean(c.tank->open_top));
  for (const Box& b : c.walls) s += fmt::format("\n[[wall]]\nmin = {}\nmax = {}\n", vec(b.min, D), vec(b.max, D));
  // The mesh by its resolved (absolute) path: the written case is read from the output folder.
  for (const GeometrySpec& g : c.geometry)
    s += fmt::format("\n[[geometry]]\nname = {}\nfile = {}\nrole = {}\nscale = {}\nrotate = {}\ntranslate = {}\n{}",
                     toml_quote(g.name), toml_quote(g.path), toml_quote(g.role), num(g.scale), vec(g.rotate, 3),
                     vec(g.translate, 3), g.role == "wall" ? fmt::format("layers = {}\n", g.layers) : "");
  const PhysicsSpec& p = c.physics;
  s += fmt::format(
      "\n[physics]\nrho0 = {}\ngravity = {}\nc0_factor = {}\nc0 = {}\nh_max = {}\ngamma = {}\nalpha = {}\n"
      "beta = {}\nphi_factor = {}\nclamp_negative_pressure = {}\nbackground_pressure = {}\nwall_viscosity = {}\n"
      "wall_D = {}\nwall_r0_factor = {}\nrho_min = {}\nrho_max = {}\n",
      num(p.rho0), vec(p.gravity, D), num(p.c0_factor), num(p.c0), num(p.h_max), num(p.gamma), num(p.alpha),
      num(p.beta), num(p.phi_factor), boolean(p.clamp_negative_pressure), num(p.background_pressure),
      boolean(p.wall_viscosity), num(p.wall_D),
      num(p.wall_r0_factor), num(p.rho_min), num(p.rho_max));
  s += write_scheme_toml(c.scheme);
  const TimeSpec& t = c.time;
  s += fmt::format(
      "\n[time]\nt_end = {}\ncourant = {}\ndt = {}\noutput_interval = {}\nframe_every = {}\n"
      "checkpoint_interval = {}\n",
      num(t.t_end), num(t.courant), num(t.dt), num(t.output_interval), t.frame_every, num(t.checkpoint_interval));
  s += fmt::format("\n[run]\nprecision = {}\nbackend = {}\nthreads = {}\nmax_lost_fraction = {}\n",
                   toml_quote(c.run.precision), toml_quote(c.run.backend), c.run.threads, num(c.run.max_lost_fraction));
  std::vector<std::string> fields;
  for (const std::string& f : c.output.fields) fields.push_back(toml_quote(f));
  s += fmt::format("\n[output]\nformat = {}\n", toml_quote(c.output.format));
  if (c.output.format == "hdf5")
    s += fmt::format("fields = [{}]\nposition = {}\ncompression = {}\n", fmt::join(fields, ", "),
                     toml_quote(c.output.position), c.output.compression);
  const GaugeSpec& g = c.gauges;
  s += fmt::format("\n[gauges]\na = {}\nfront_min_neighbours = {}\ncolumn_band = {}\ncolumn_wall_x = {}\n",
                   num(g.a), num(g.front_min_neighbours), num(g.column_band), num(g.column_wall_x));
  for (const ProbeSpec& pr : g.probes)
    s += fmt::format("\n[[gauges.probe]]\nname = {}\nposition = {}\n", toml_quote(pr.name), vec(pr.position, D));
  s += write_measures_toml(c);
  return s;
}

}  // namespace gridsph
