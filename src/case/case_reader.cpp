// Validation of a parsed case table, section by section, into a CaseConfig.
#include "case/case_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "case/case_geometry.hpp"
#include "case/case_limits.hpp"
#include "case/case_overrides.hpp"
#include "case/case_schema.hpp"
#include "case/geometry_parts.hpp"
#include "case/scheme_keys.hpp"
#include "case/table_view.hpp"
#include "case/toml_context.hpp"
#include "case/measure_reader.hpp"
#include "model/precision_names.hpp"

namespace gridsph {

namespace {

std::string vec_text(const Vec3d& v, int dim) {
  std::string s = "[";
  for (int d = 0; d < dim; ++d) s += (d ? ", " : "") + fmt::format("{}", v[d]);
  return s + "]";
}

Box read_box(const View& s, int dim) {
  Box b;
  b.min = s.vec_req("min", dim);
  b.max = s.vec_req("max", dim);
  for (int d = 0; d < dim; ++d) s.check(b.max[d] > b.min[d], "max", "must be > min on every axis");
  return b;
}

bool box_inside(const Box& b, const Box& outer, int dim) {
  for (int d = 0; d < dim; ++d)
    if (b.min[d] < outer.min[d] || b.max[d] > outer.max[d]) return false;
  return true;
}

void read_physics(const View& s, CaseConfig& c) {
  PhysicsSpec& p = c.physics;
  p.rho0 = s.number("rho0", p.rho0);
  s.positive("rho0", p.rho0);
  Vec3d g{0, 0, 0};
  g[size_t(c.dim - 1)] = -9.81;  // down the last axis (y in 2D, z in 3D)
  p.gravity = s.vec("gravity", c.dim, g);
  p.c0_factor = s.number("c0_factor", p.c0_factor);
  s.positive("c0_factor", p.c0_factor);
  p.c0 = s.number("c0", p.c0);
  s.non_negative("c0", p.c0);
  p.h_max = s.number("h_max", p.h_max);
  s.non_negative("h_max", p.h_max);
  p.gamma = s.number("gamma", p.gamma);
  s.check(p.gamma >= 1, "gamma", "must be >= 1");
  // Their defaults are the scheme preset's (modern: DualSPHysics' 0.01 and 0).
  const SchemePhysicsDefaults def = scheme_physics_defaults(c.scheme.preset);
  p.alpha = s.number("alpha", def.alpha);
  s.non_negative("alpha", p.alpha);
  p.beta = s.number("beta", def.beta);
  s.non_negative("beta", p.beta);
  p.phi_factor = s.number("phi_factor", p.phi_factor);
  s.positive("phi_factor", p.phi_factor);
  p.clamp_negative_pressure = s.boolean("clamp_negative_pressure", p.clamp_negative_pressure);
  p.background_pressure = s.number("background_pressure", p.background_pressure);
  s.non_negative("background_pressure", p.background_pressure);
  p.wall_viscosity = s.boolean("wall_viscosity", p.wall_viscosity);
  p.wall_D = s.number("wall_D", p.wall_D);
  s.non_negative("wall_D", p.wall_D);
  p.wall_r0_factor = s.number("wall_r0_factor", p.wall_r0_factor);
  s.positive("wall_r0_factor", p.wall_r0_factor);
  // Density range of a fluid particle; outside it the particle is removed (DualSPHysics'
  // RhopOut). The ceiling defaults to 1.3 rho0: a particle compressed by 30 % at Mach 0.1 means a
  // blown-up pair. There is no floor by default: with summation density a particle at the free
  // surface has fewer neighbours, and a lone droplet has only its self term m W(0) (0.27 rho0 in
  // the dam break, 0.58 rho0 at the column's corners at t = 0), so DualSPHysics' 0.7 rho0 floor,
  // made for its continuity-equation density, would remove the free surface.
  p.rho_min = s.number("rho_min", 0.0);
  s.check(p.rho_min >= 0 && p.rho_min < p.rho0, "rho_min", fmt::format("must be in [0, rho0 = {})", p.rho0));
  p.rho_max = s.number("rho_max", 1.3 * p.rho0);
  s.check(p.rho_max > p.rho0, "rho_max", fmt::format("must be > rho0 = {}", p.rho0));
}

void read_time(const View& s, TimeSpec& t) {
  t.t_end = s.number("t_end", t.t_end);
  s.positive("t_end", t.t_end);
  t.courant = s.number("courant", t.courant);
  s.check(t.courant > 0 && t.courant <= 1, "courant", "must be in (0, 1]");
  t.dt = s.number("dt", t.dt);
  s.non_negative("dt", t.dt);
  t.output_interval = s.number("output_interval", t.output_interval);
  s.positive("output_interval", t.output_interval);
  t.frame_every = s.integer("frame_every", t.frame_every);
  s.check(t.frame_every >= 0, "frame_every", "must be >= 0");
  t.checkpoint_interval = s.number("checkpoint_interval", t.checkpoint_interval);
  s.non_negative("checkpoint_interval", t.checkpoint_interval);
}

void read_run(const View& s, const SchemeSpec& scheme, RunSpec& r) {
  r.precision = s.string("precision", r.precision);
  s.check(is_precision_name(r.precision), "precision", "must be " + precision_names_text(true));
  r.backend = s.string("backend", r.backend);
  s.check(r.backend == "cpu" || r.backend == "cuda", "backend", "must be \"cpu\" or \"cuda\"");
  (void)scheme;  // every scheme runs on both backends
  r.threads = s.integer("threads", r.threads);
  s.check(r.threads >= 0 && r.threads <= 4096, "threads", "must be in [0, 4096] (0: all cores)");
  r.max_lost_fraction = s.number("max_lost_fraction", r.max_lost_fraction);
  s.check(r.max_lost_fraction >= 0 && r.max_lost_fraction <= 1, "max_lost_fraction", "must be in [0, 1]");
}

void read_output(const View& s, OutputSpec& o) {
  o.format = s.string("format", o.format);
  s.check(o.format == "vtp" || o.format == "hdf5", "format", "must be \"vtp\" or \"hdf5\"");
  if (const toml::node* n = s.node("fields")) {
    const toml::array* a = n->as_array();
    if (!a) s.fail("fields", "must be an array of field names");
    std::vector<std::string> fields;
    for (const toml::node& e : *a) {
      const auto* v = e.as_string();
      const auto& names = output_field_names();
      if (!v || std::find(names.begin(), names.end(), v->get()) == names.end())
        s.fail("fields", fmt::format("must name fields out of {}", fmt::join(names, ", ")));
      if (std::find(fields.begin(), fields.end(), v->get()) != fields.end())
        s.fail("fields", fmt::format("names \"{}\" twice", v->get()));
      fields.push_back(v->get());
    }
    o.fields = fields;
  }
  o.position = s.string("position", o.position);
  s.check(o.position == "double" || o.position == "float" || o.position == "exact", "position",
          "must be \"double\", \"float\" or \"exact\"");
  o.compression = s.integer("compression", o.compression);
  s.check(o.compression >= 0 && o.compression <= 9, "compression", "must be in [0, 9] (a deflate level; 0: none)");
  const bool hdf5_only = s.has("fields") || s.has("position") || s.has("compression");
  s.check(o.format == "hdf5" || !hdf5_only, "format",
          "must be \"hdf5\" for fields, position or compression (vtp frames hold every field in double)");
}

void read_gauges(const TomlContext& ctx, const toml::table& root, CaseConfig& c) {
  View s(ctx, section(root, "gauges"), "gauges");
  GaugeSpec& g = c.gauges;
  g.a = s.number("a", g.a);
  s.non_negative("a", g.a);
  g.front_min_neighbours = s.number("front_min_neighbours", g.front_min_neighbours);
  s.non_negative("front_min_neighbours", g.front_min_neighbours);
  g.column_band = s.number("column_band", g.column_band);
  s.non_negative("column_band", g.column_band);
  g.column_wall_x = s.number("column_wall_x", g.column_wall_x);
  const toml::table* gt = section(root, "gauges");
  if (!gt) return;
  std::set<std::string> names;
  for (View& p : sections(ctx, *gt, "probe", "gauges.")) {
    ProbeSpec probe;
    probe.name = p.string("name", "");
    p.require("name");
    bool ident = !probe.name.empty();
    for (char ch : probe.name)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) ident = false;
    p.check(ident, "name", "must be a non-empty identifier (letters, digits, _)");
    p.check(names.insert(probe.name).second, "name", "is used by another probe");
    probe.position = p.vec_req("position", c.dim);
    g.probes.push_back(probe);
  }
}

// [[geometry]] parts: their keys (the meshes themselves are loaded by check_geometry).
void read_geometry(const TomlContext& ctx, const toml::table& root, CaseConfig& c) {
  std::set<std::string> names;
  for (const View& g : sections(ctx, root, "geometry")) {
    GeometrySpec s;
    g.require("file");
    s.file = g.string("file", "");
    g.check(!s.file.empty(), "file", "must name a mesh file (STL, OBJ or PLY)");
    g.check(c.dim == 3, "file", "a mesh part needs a 3D case (case.dimension = 3)");
    std::filesystem::path p(s.file);
    if (p.is_relative()) p = std::filesystem::path(ctx.file).parent_path() / p;  // next to the case file
    s.path = std::filesystem::absolute(p).lexically_normal().string();
    s.role = g.string("role", s.role);
    g.check(s.role == "fluid" || s.role == "wall" || s.role == "void", "role",
            "must be \"fluid\", \"wall\" or \"void\"");
    s.name = g.string("name", fmt::format("geometry{}", c.geometry.size()));
    g.check(!s.name.empty(), "name", "must not be empty");
    g.check(names.insert(s.name).second, "name", "is used by another [[geometry]] part");
    s.scale = g.number("scale", s.scale);
    g.positive("scale", s.scale);
    s.rotate = g.vec("rotate", 3, s.rotate);
    s.translate = g.vec("translate", 3, s.translate);
    s.layers = g.integer("layers", s.layers);
    g.check(s.layers >= 0 && s.layers <= 64, "layers", "must be in [0, 64] (0: ceil(support/dx))");
    g.check(s.role == "wall" || !g.has("layers"), "layers", "applies to a wall part only");
    c.geometry.push_back(s);
  }
}

// Each [[geometry]] mesh loaded and checked (exit 2 on a bad one, at its key); returns the
// lattice points its bounds hold, an upper estimate of the particles it makes.
double check_geometry_parts(const TomlContext& ctx, const toml::table& root, const CaseConfig& c) {
  std::vector<View> views = sections(ctx, root, "geometry");
  double n = 0;
  for (size_t i = 0; i < c.geometry.size(); ++i) {
    try {
      const geometry::TriangleMesh m = load_part(c, c.geometry[i]);
      const geometry::Bounds b = geometry::bounds(m);
      double k = 1;
      for (int d = 0; d < 3; ++d) k *= std::floor((b.max[d] - b.min[d]) / c.dx) + 1;
      if (c.geometry[i].role != "void") n += k;
    } catch (const PartError& e) {
      views[i].fail(e.key.c_str(), e.what());
    }
  }
  return n;
}

// Geometry that is valid piece by piece but not as a whole, and the memory the case would need.
void check_geometry(const TomlContext& ctx, const toml::table& root, const CaseConfig& c) {
  std::vector<View> fluids = sections(ctx, root, "fluid");
  const bool mesh_fluid = std::any_of(c.geometry.begin(), c.geometry.end(), [](const GeometrySpec& g) { return g.role == "fluid"; });
  if (c.fluid.empty() && !mesh_fluid)
    throw InputError(ctx.file, 0, "fluid", "", "the case has no [[fluid]] box and no [[geometry]] part with role = "
                                               "\"fluid\", so no fluid particle");
  double n_fluid = 0;
  for (size_t i = 0; i < c.fluid.size(); ++i) {
    const Box& b = c.fluid[i];
    double n = 1;
    for (int d = 0; d < c.dim; ++d) n *= lattice_count(b.min[d], b.max[d], c.dx);
    n_fluid += n;
    if (!box_inside(b, c.domain, c.dim))
      fluids[i].fail("max", "fluid box lies outside the domain " + vec_text(c.domain.min, c.dim) + " .. " +
                                vec_text(c.domain.max, c.dim));
  }
  if (n_fluid == 0 && !mesh_fluid)
    fluids[0].fail("max", fmt::format("the fluid boxes contain no lattice point at dx = {} "
                                      "(no fluid particle; a box must be at least dx/2 wide)", c.dx));
  if (c.tank) {
    View t(ctx, section(root, "tank"), "tank");
    double L = tank_layers(c) * c.dx;
    Box outer = c.tank->inner;
    for (int d = 0; d < c.dim; ++d) outer.min[d] -= L, outer.max[d] += L;
    if (c.tank->open_top) outer.max[size_t(c.dim - 1)] = c.tank->inner.max[size_t(c.dim - 1)];
    if (!box_inside(outer, c.domain, c.dim))
      t.fail("max", fmt::format("the tank with its {} wall layers ({} .. {}) does not fit in the domain {} .. {}",
                                tank_layers(c), vec_text(outer.min, c.dim), vec_text(outer.max, c.dim),
                                vec_text(c.domain.min, c.dim), vec_text(c.domain.max, c.dim)));
  }
  std::vector<View> walls = sections(ctx, root, "wall");
  for (size_t i = 0; i < c.walls.size(); ++i)
    if (!box_inside(c.walls[i], c.domain, c.dim))
      walls[i].fail("max", "wall box lies outside the domain " + vec_text(c.domain.min, c.dim) + " .. " +
                               vec_text(c.domain.max, c.dim));
  View dom(ctx, section(root, "domain"), "domain");
  for (int d = 0; d < c.dim; ++d)
    if (c.periodic[size_t(d)]) {
      const std::string why = periodic_problem(c, d);
      if (!why.empty()) dom.fail("periodic", fmt::format("axis {} ({}): {}", d, "xyz"[d], why));
    }
  const double cells = search_cell_count(c);
  double n = estimate_particle_count(c) + check_geometry_parts(ctx, root, c);
  double need = n * kBytesPerParticle + cells * 16.0, avail = available_memory_bytes();
  if (need > avail) {
    View r(ctx, section(root, "resolution"), "resolution");
    r.fail("dx", fmt::format("the case needs about {:.3g} particles and {:.3g} search cells, {:.3g} GB at ~{} "
                             "bytes a particle, but only {:.3g} GB of memory is available; use a larger dx",
                             n, cells, need * 1e-9, kBytesPerParticle, avail * 1e-9));
  }
  // The search grid: 32-bit cell indices (the lost bin ncells included).
  if (cells > double(std::numeric_limits<int32_t>::max() - 2)) {
    View d(ctx, section(root, "domain"), "domain");
    d.fail("max", fmt::format("the domain needs {:.3g} search cells of the kernel's support (at most 2^31 - 2): use a smaller "
                              "domain or a larger dx", cells));
  }

}

CaseConfig validate(const toml::table& root, const TomlContext& ctx) {
  CaseConfig c;
  c.source = ctx.file;

  View cs(ctx, section(root, "case"), "case");
  if (!cs.present()) throw InputError(ctx.file, 0, "case.dimension", "", "is required (section [case])");
  c.name = cs.string("name", c.name);
  cs.require("dimension");
  c.dim = cs.integer("dimension", c.dim);
  cs.check(c.dim >= 1 && c.dim <= 3, "dimension", "must be 1, 2 or 3");
  c.origin = cs.vec("origin", c.dim, {0, 0, 0});

  View dom(ctx, section(root, "domain"), "domain");
  if (!dom.present()) throw InputError(ctx.file, 0, "domain", "", "section [domain] with min and max is required");
  c.domain = read_box(dom, c.dim);
  c.periodic = dom.flags("periodic", c.dim);

  View res(ctx, section(root, "resolution"), "resolution");
  if (!res.present()) throw InputError(ctx.file, 0, "resolution.dx", "", "is required (section [resolution])");
  c.dx = res.number_req("dx");
  res.positive("dx", c.dx);
  c.h_factor = res.number("h_factor", c.h_factor);
  res.check(c.h_factor >= 1.0 && c.h_factor <= 2.5, "h_factor", "must be in [1.0, 2.5]");

  for (const View& f : sections(ctx, root, "fluid")) c.fluid.push_back(read_box(f, c.dim));

  View tank(ctx, section(root, "tank"), "tank");
  if (tank.present()) {
    TankSpec t;
    t.inner = read_box(tank, c.dim);
    t.layers = tank.integer("layers", t.layers);
    tank.check(t.layers >= 0, "layers", "must be >= 0 (0: ceil(support/dx), the kernel's support: 2h or 3h)");
    t.open_top = tank.boolean("open_top", t.open_top);
    c.tank = t;
  }
  for (const View& w : sections(ctx, root, "wall")) c.walls.push_back(read_box(w, c.dim));
  read_geometry(ctx, root, c);

  c.scheme = read_scheme(section(root, "scheme"), ctx);  // before [physics]: the preset sets defaults there
  read_physics(View(ctx, section(root, "physics"), "physics"), c);
  read_time(View(ctx, section(root, "time"), "time"), c.time);
  read_run(View(ctx, section(root, "run"), "run"), c.scheme, c.run);
  read_output(View(ctx, section(root, "output"), "output"), c.output);
  read_gauges(ctx, root, c);
  read_measures(ctx, root, c);
  check_geometry(ctx, root, c);
  check_mode_represents_case(c, c.run.precision);
  return c;
}

}  // namespace

CaseConfig read_case_string(const std::string& text, const std::string& source_name,
                            const std::vector<std::string>& sets) {
  TomlContext ctx{source_name};
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(source_name, int(e.source().begin.line), "", "", std::string(e.description()));
  }
  check_unknown_keys(root, ctx);  // typos in the file, with their line
  apply_overrides(root, sets, ctx);
  return validate(root, ctx);
}

CaseConfig read_case_file(const std::string& path, const std::vector<std::string>& sets) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "", std::string("cannot open the case file: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return read_case_string(ss.str(), path, sets);
}

namespace {
std::vector<std::string> joined(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  std::vector<std::string> r = a;
  r.insert(r.end(), b.begin(), b.end());
  return r;
}
}  // namespace

CaseLoader case_file_loader(const std::string& path, const std::vector<std::string>& sets) {
  return [path, sets](const std::vector<std::string>& extra) { return read_case_file(path, joined(sets, extra)); };
}

CaseLoader case_text_loader(const std::string& text, const std::string& source, const std::vector<std::string>& sets) {
  return [text, source, sets](const std::vector<std::string>& extra) {
    return read_case_string(text, source, joined(sets, extra));
  };
}

}  // namespace gridsph
