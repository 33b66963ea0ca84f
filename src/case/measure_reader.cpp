#include "case/measure_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "case/geometry_parts.hpp"
#include "case/table_view.hpp"

namespace fs = std::filesystem;

namespace gridsph {
namespace {

bool identifier(const std::string& s) {
  if (s.empty()) return false;
  for (char ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-')) return false;
  return true;
}

// A list of points, each an array of n numbers: [[x, y], [x, y]].
std::vector<MeasureVec> vec_list(const View& v, const char* k, int n) {
  std::vector<MeasureVec> out;
  const toml::node* node = v.node(k);
  if (!node) return out;
  const toml::array* a = node->as_array();
  const std::string shape = n == 1 ? "[[x], ...]" : (n == 2 ? "[[x, y], ...]" : "[[x, y, z], ...]");
  if (!a || a->empty()) v.fail(k, fmt::format("must be a non-empty array of points, {}", shape));
  for (const toml::node& e : *a) {
    const toml::array* p = e.as_array();
    if (!p || int(p->size()) != n) v.fail(k, fmt::format("must be an array of points of {} numbers each, {}", n, shape));
    MeasureVec x{0, 0, 0};
    for (int d = 0; d < n; ++d) {
      const toml::node& c = (*p)[size_t(d)];
      if (c.is_integer()) x[size_t(d)] = double(c.as_integer()->get());
      else if (c.is_floating_point()) x[size_t(d)] = c.as_floating_point()->get();
      else v.fail(k, "must contain numbers only");
      if (!std::isfinite(x[size_t(d)])) v.fail(k, "must contain finite numbers only");
    }
    out.push_back(x);
  }
  return out;
}

std::vector<double> number_list(const View& v, const char* k) {
  std::vector<double> out;
  const toml::node* node = v.node(k);
  if (!node) return out;
  const toml::array* a = node->as_array();
  if (!a || a->empty()) v.fail(k, "must be a non-empty array of numbers");
  for (const toml::node& c : *a) {
    if (c.is_integer()) out.push_back(double(c.as_integer()->get()));
    else if (c.is_floating_point()) out.push_back(c.as_floating_point()->get());
    else v.fail(k, "must contain numbers only");
  }
  return out;
}

bool inside_domain(const MeasureVec& x, const CaseConfig& c) {
  for (int d = 0; d < c.dim; ++d)
    if (!(x[size_t(d)] >= c.domain.min[d] && x[size_t(d)] <= c.domain.max[d])) return false;
  return true;
}

std::string point_text(const MeasureVec& x, int n) {
  std::string s = "[";
  for (int d = 0; d < n; ++d) s += (d ? ", " : "") + fmt::format("{}", x[size_t(d)]);
  return s + "]";
}

// The first line of a CSV file, split at commas (the reference's column names).
std::vector<std::string> csv_header(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string col; std::getline(ss, col, ',');) out.push_back(col);
  return out;
}

// reference_columns = ["P1", ...]: names of the reference file's columns (its header), t excepted.
std::vector<std::string> reference_columns(const View& v, const std::string& reference) {
  std::vector<std::string> out;
  const char* k = "reference_columns";
  const toml::node* node = v.node(k);
  if (!node) return out;
  v.check(!reference.empty(), k, "needs a reference file (reference = \"file.csv\")");
  const toml::array* a = node->as_array();
  if (!a || a->empty()) v.fail(k, "must be a non-empty array of the reference file's column names");
  const std::vector<std::string> header = csv_header(reference);
  const auto after_t = header.begin() + (header.empty() ? 0 : 1);  // the first column is t
  for (const toml::node& e : *a) {
    const auto* s = e.as_string();
    if (!s) v.fail(k, "must contain column names (strings) only");
    const std::string col = s->get();
    if (std::find(after_t, header.end(), col) == header.end())
      v.fail(k, fmt::format("names \"{}\", which is not a column of {} (its columns after t: {})", col, reference,
                            fmt::join(after_t, header.end(), ", ")));
    out.push_back(col);
  }
  return out;
}

// The keys every measure has.
void read_common(const TomlContext& ctx, const View& v, const CaseConfig& c, std::set<std::string>& names,
                 MeasureCommon& m) {
  v.require("name");
  m.name = v.string("name", "");
  v.check(identifier(m.name), "name", "must be a non-empty name of letters, digits, _ and - (it names measure/NAME.csv)");
  v.check(names.insert(m.name).second, "name", "is used by another measure");
  v.check(!(v.has("every") && v.has("every_steps")), "every_steps", "cannot be given with every (one rate per measure)");
  m.every.seconds = v.number("every", v.has("every_steps") ? 0.0 : c.time.output_interval);
  if (v.has("every")) v.positive("every", m.every.seconds);
  m.every.steps = v.integer("every_steps", 0);
  if (v.has("every_steps")) v.check(m.every.steps >= 1, "every_steps", "must be >= 1 (1: every step)");
  m.reference = v.string("reference", "");
  if (!m.reference.empty()) {
    fs::path ref(m.reference);
    if (ref.is_relative() && ctx.file.find('<') == std::string::npos)
      ref = fs::path(ctx.file).parent_path() / ref;  // relative to the case file
    std::error_code ec;
    v.check(fs::is_regular_file(ref, ec), "reference", "is not a readable file (a CSV whose first column is t)");
    m.reference = fs::absolute(ref).lexically_normal().string();
  }
  m.reference_columns = reference_columns(v, m.reference);
}

MeasureVec unit(const View& v, const char* k, const MeasureVec& n, int dim) {
  double len = 0;
  for (int d = 0; d < dim; ++d) len += n[size_t(d)] * n[size_t(d)];
  v.check(len > 0, k, "must not be the zero vector");
  if (std::fabs(len - 1) <= 1e-15) return n;  // unit already (as written back): read back unchanged
  MeasureVec u{0, 0, 0};
  for (int d = 0; d < dim; ++d) u[size_t(d)] = n[size_t(d)] / std::sqrt(len);
  return u;
}

void read_point(const TomlContext& ctx, const View& v, CaseConfig& c, std::set<std::string>& names) {
  PointMeasure m;
  read_common(ctx, v, c, names, m);
  const bool line = v.has("from") || v.has("to") || v.has("n");
  v.check(!(line && v.has("at")), "at", "cannot be given with from/to/n (either points or a line of them)");
  if (line) {
    v.require("from");
    v.require("to");
    v.require("n");
    m.from = v.vec_req("from", c.dim);
    m.to = v.vec_req("to", c.dim);
    m.n = v.integer("n", 0);
    v.check(m.n >= 2 && m.n <= 100000, "n", "must be in [2, 100000] (the points of the line, its ends included)");
    v.check(inside_domain(m.from, c), "from", "must lie inside [domain]");
    v.check(inside_domain(m.to, c), "to", "must lie inside [domain]");
  } else {
    v.check(v.has("at"), "at", "is required (the points: at = [[x, y], ...]; or a line: from, to, n)");
    m.at = vec_list(v, "at", c.dim);
    v.check(m.at.size() <= 100000, "at", "must have at most 100000 points");
    for (const MeasureVec& x : m.at)
      v.check(inside_domain(x, c), "at", fmt::format("has the point {}, outside [domain]", point_text(x, c.dim)));
  }
  m.dry_threshold = v.number("dry_threshold", m.dry_threshold);
  v.check(m.dry_threshold > 0 && m.dry_threshold < 1, "dry_threshold", "must be in (0, 1) (a share of the kernel sum)");
  m.face = v.string("face", m.face);
  v.check(m.face == "none" || m.face == "disc" || m.face == "square", "face", "must be \"none\", \"disc\" or \"square\"");
  if (m.face != "none") {
    m.face_size = v.number_req("face_size");
    v.positive("face_size", m.face_size);
    m.face_normal = unit(v, "face_normal", v.vec_req("face_normal", c.dim), c.dim);
  } else {
    v.check(!v.has("face_size") && !v.has("face_normal"), v.has("face_size") ? "face_size" : "face_normal",
            "needs face = \"disc\" or \"square\"");
  }
  c.measures.points.push_back(m);
}

void read_elevation(const TomlContext& ctx, const View& v, CaseConfig& c, std::set<std::string>& names) {
  ElevationMeasure m;
  read_common(ctx, v, c, names, m);
  v.check(c.dim >= 2, "at", "needs a 2D or 3D case (a vertical line at the horizontal coordinates)");
  v.require("at");
  m.at = vec_list(v, "at", c.dim - 1);
  const int up = c.dim - 1;
  for (const MeasureVec& x : m.at)
    for (int d = 0; d < up; ++d)
      v.check(x[size_t(d)] >= c.domain.min[d] && x[size_t(d)] <= c.domain.max[d], "at",
              fmt::format("has the line at {}, outside [domain]", point_text(x, up)));
  m.threshold = v.number("threshold", m.threshold);
  v.check(m.threshold > 0 && m.threshold < 1, "threshold", "must be in (0, 1) (a share of the kernel sum)");
  m.from = v.number("from", c.domain.min[up]);
  m.to = v.number("to", c.domain.max[up]);
  v.check(m.from >= c.domain.min[up] && m.from < c.domain.max[up], "from", "must lie in [domain] on the vertical axis");
  v.check(m.to > m.from && m.to <= c.domain.max[up], "to", "must be > from and inside [domain] on the vertical axis");
  c.measures.elevations.push_back(m);
}

void read_flow(const TomlContext& ctx, const View& v, CaseConfig& c, std::set<std::string>& names) {
  FlowMeasure m;
  read_common(ctx, v, c, names, m);
  v.check(c.dim >= 2, "centre", "needs a 2D or 3D case");
  m.centre = v.vec_req("centre", c.dim);
  v.check(inside_domain(m.centre, c), "centre", "must lie inside [domain]");
  m.normal = unit(v, "normal", v.vec_req("normal", c.dim), c.dim);
  m.size = number_list(v, "size");
  m.radius = v.number("radius", 0);
  if (c.dim == 2) {
    v.check(!v.has("radius"), "radius", "is for a 3D disc; a 2D gate is a segment of size = [length]");
    v.check(m.size.size() == 1, "size", "is required: [length] of the 2D gate (a segment across the normal)");
    v.positive("size", m.size[0]);
  } else {
    v.check(v.has("size") != v.has("radius"), "size", "one of size = [a, b] (a rectangle) or radius (a disc) is required");
    if (v.has("radius")) v.positive("radius", m.radius);
    if (v.has("size")) {
      v.check(m.size.size() == 2 && m.size[0] > 0 && m.size[1] > 0, "size", "must be [a, b], both > 0");
      int axis = -1;
      for (int d = 0; d < 3; ++d)
        if (std::fabs(m.normal[size_t(d)]) == 1) axis = d;
      v.check(axis >= 0, "normal", "must lie along an axis for a rectangle (size = [a, b] along the two other axes)");
    }
  }
  m.thickness = v.number("thickness", 0);
  v.non_negative("thickness", m.thickness);
  c.measures.flows.push_back(m);
}

void read_force(const TomlContext& ctx, const View& v, CaseConfig& c, std::set<std::string>& names) {
  ForceMeasure m;
  read_common(ctx, v, c, names, m);
  if (v.has("geometry")) {  // the box around a [[geometry]] wall part, by its name
    v.check(!v.has("min") && !v.has("max"), "geometry", "names the box itself: give either geometry or min and max");
    const std::string name = v.string("geometry", "");
    auto g = std::find_if(c.geometry.begin(), c.geometry.end(), [&](const GeometrySpec& s) { return s.name == name; });
    v.check(g != c.geometry.end(), "geometry", "names no [[geometry]] part");
    v.check(g->role == "wall", "geometry", "must name a wall part (the force is on wall particles)");
    geometry::Bounds b;
    try {
      b = geometry::bounds(load_part(c, *g));
    } catch (const PartError& e) {
      v.fail("geometry", e.what());
    }
    // Its particles lie inside its solid, so inside its bounds; a hair wider for the ones on them.
    for (int d = 0; d < 3; ++d) {
      const double hair = 1e-9 * (b.max[d] - b.min[d]) + 1e-12;
      m.min[size_t(d)] = b.min[d] - hair, m.max[size_t(d)] = b.max[d] + hair;
    }
  } else {
    m.min = v.vec_req("min", c.dim);
    m.max = v.vec_req("max", c.dim);
  }
  for (int d = 0; d < c.dim; ++d) v.check(m.max[size_t(d)] > m.min[size_t(d)], "max", "must be > min on every axis");
  for (int d = 0; d < c.dim; ++d) m.about[size_t(d)] = 0.5 * (m.min[size_t(d)] + m.max[size_t(d)]);
  m.about = v.vec("about", c.dim, m.about);
  c.measures.forces.push_back(m);
}

std::string every_toml(const MeasureEvery& e) {
  return e.steps > 0 ? fmt::format("every_steps = {}\n", e.steps) : fmt::format("every = {}\n", e.seconds);
}
std::string common_toml(const MeasureCommon& m) {
  std::string s = fmt::format("name = {}\n", toml_quote(m.name)) + every_toml(m.every);
  if (!m.reference.empty()) s += fmt::format("reference = {}\n", toml_quote(m.reference));
  if (!m.reference_columns.empty()) {
    s += "reference_columns = [";
    for (size_t k = 0; k < m.reference_columns.size(); ++k) s += (k ? ", " : "") + toml_quote(m.reference_columns[k]);
    s += "]\n";
  }
  return s;
}
std::string list_toml(const std::vector<MeasureVec>& pts, int n) {
  std::string s = "[";
  for (size_t k = 0; k < pts.size(); ++k) s += (k ? ", " : "") + point_text(pts[k], n);
  return s + "]";
}

}  // namespace

void read_measures(const TomlContext& ctx, const toml::table& root, CaseConfig& c) {
  const toml::table* mt = section(root, "measure");
  if (!mt) return;
  std::set<std::string> names;
  for (View& v : sections(ctx, *mt, "point", "measure.")) read_point(ctx, v, c, names);
  for (View& v : sections(ctx, *mt, "elevation", "measure.")) read_elevation(ctx, v, c, names);
  for (View& v : sections(ctx, *mt, "flow", "measure.")) read_flow(ctx, v, c, names);
  for (View& v : sections(ctx, *mt, "force", "measure.")) read_force(ctx, v, c, names);
}

std::string write_measures_toml(const CaseConfig& c) {
  std::string s;
  const int D = c.dim;
  for (const PointMeasure& m : c.measures.points) {
    s += "\n[[measure.point]]\n" + common_toml(m);
    if (m.n > 0) s += fmt::format("from = {}\nto = {}\nn = {}\n", point_text(m.from, D), point_text(m.to, D), m.n);
    else s += fmt::format("at = {}\n", list_toml(m.at, D));
    s += fmt::format("dry_threshold = {}\nface = {}\n", m.dry_threshold, toml_quote(m.face));
    if (m.face != "none") s += fmt::format("face_size = {}\nface_normal = {}\n", m.face_size, point_text(m.face_normal, D));
  }
  for (const ElevationMeasure& m : c.measures.elevations)
    s += "\n[[measure.elevation]]\n" + common_toml(m) +
         fmt::format("at = {}\nthreshold = {}\nfrom = {}\nto = {}\n", list_toml(m.at, D - 1), m.threshold, m.from, m.to);
  for (const FlowMeasure& m : c.measures.flows) {
    s += "\n[[measure.flow]]\n" + common_toml(m) +
         fmt::format("centre = {}\nnormal = {}\n", point_text(m.centre, D), point_text(m.normal, D));
    if (m.radius > 0) s += fmt::format("radius = {}\n", m.radius);
    else s += fmt::format("size = [{}]\n", fmt::join(m.size, ", "));
    s += fmt::format("thickness = {}\n", m.thickness);
  }
  for (const ForceMeasure& m : c.measures.forces)
    s += "\n[[measure.force]]\n" + common_toml(m) +
         fmt::format("min = {}\nmax = {}\nabout = {}\n", point_text(m.min, D), point_text(m.max, D), point_text(m.about, D));
  return s;
}

}  // namespace gridsph
