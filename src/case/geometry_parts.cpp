#include "case/geometry_parts.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <unordered_map>

#include <sys/resource.h>

#include <fmt/format.h>

#include "case/case_geometry.hpp"
#include "case/input_error.hpp"
#include "geometry/lattice_fill.hpp"
#include "geometry/mesh_checks.hpp"
#include "geometry/mesh_distance.hpp"
#include "geometry/mesh_inside.hpp"
#include "geometry/mesh_reader.hpp"
#include "geometry/mesh_transform.hpp"

namespace gridsph {

namespace {

std::string point_text(const geometry::P3& p) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", p[0], p[1], p[2]); }

bool in_box(const Vec3d& p, const Box& b) {  // half-open, as the box fill
  for (int d = 0; d < 3; ++d)
    if (p[d] < b.min[d] || p[d] >= b.max[d]) return false;
  return true;
}

// Keeps the points (and their normals, when given) for which keep(p) holds; returns how many went.
template <class Keep>
size_t keep_if(std::vector<Vec3d>& pts, std::vector<Vec3d>* normals, Keep&& keep) {
  size_t w = 0;
  for (size_t i = 0; i < pts.size(); ++i)
    if (keep(pts[i])) {
      pts[w] = pts[i];
      if (normals) (*normals)[w] = (*normals)[i];
      ++w;
    }
  const size_t gone = pts.size() - w;
  pts.resize(w);
  if (normals) normals->resize(w);
  return gone;
}

// Whether a point lies within r of one of `pts` (a hash grid of cell r over them).
class NearPoints {
 public:
  NearPoints(const std::vector<Vec3d>& pts, double r) : pts_(pts), r_(r) {
    grid_.reserve(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) grid_.emplace(key(cell(pts[i], 0), cell(pts[i], 1), cell(pts[i], 2)), i);
  }
  bool near(const Vec3d& p) const {
    for (int64_t dz = -1; dz <= 1; ++dz)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dxi = -1; dxi <= 1; ++dxi) {
          auto range = grid_.equal_range(key(cell(p, 0) + dxi, cell(p, 1) + dy, cell(p, 2) + dz));
          for (auto it = range.first; it != range.second; ++it) {
            const Vec3d& q = pts_[it->second];
            const double e0 = p[0] - q[0], e1 = p[1] - q[1], e2 = p[2] - q[2];
            if (e0 * e0 + e1 * e1 + e2 * e2 < r_ * r_) return true;
          }
        }
    return false;
  }

 private:
  int64_t cell(const Vec3d& p, int d) const { return int64_t(std::floor(p[size_t(d)] / r_)); }
  static uint64_t key(int64_t a, int64_t b, int64_t c) {
    return uint64_t(a) * 0x9E3779B97F4A7C15ull ^ uint64_t(b) * 0xC2B2AE3D27D4EB4Full ^ uint64_t(c) * 0x165667B19E3779F9ull;
  }
  const std::vector<Vec3d>& pts_;
  double r_;
  std::unordered_multimap<uint64_t, size_t> grid_;
};


// The fluid points part `part` appended, [begin, end) of the fluid list.
struct FluidRange {
  size_t begin, end, part;
};

// The process' peak resident memory so far [MiB] (Linux reports ru_maxrss in KiB).
double peak_rss_mib() {
  struct rusage u {};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

// A fluid mesh is the water's own shape: where it reaches into a wall's solid further than the
// lattice's half spacing (a point on a shared face may fall either way), the two meshes disagree
// and dropping the overlap silently would change the water's volume. A fluid box, by contrast,
// is meant to be clipped by the walls ("fill up to z = 0.3 inside the tank mesh").
void check_fluid_meets_walls(const CaseConfig& c, const std::vector<geometry::TriangleMesh>& meshes,
                             const std::vector<Vec3d>& fluid, const std::vector<FluidRange>& fluid_from,
                             const std::vector<size_t>& wall_parts, const std::vector<geometry::RowCrossings>& solids) {
  for (size_t w = 0; w < wall_parts.size(); ++w) {
    std::unique_ptr<geometry::NearSurface> surface;  // built only where a point is inside
    for (const FluidRange& f : fluid_from) {
      size_t deep = 0;
      Vec3d first{0, 0, 0};
      for (size_t i = f.begin; i < f.end; ++i) {
        if (!solids[w].inside(fluid[i])) continue;
        if (!surface) surface = std::make_unique<geometry::NearSurface>(meshes[wall_parts[w]], 0.5 * c.dx);
        geometry::P3 q;
        double dist;
        if (surface->nearest(fluid[i], q, dist)) continue;  // within dx/2 of the wall's face
        if (deep++ == 0) first = fluid[i];
      }
      if (deep)
        throw InputError(c.source, 0, fmt::format("geometry[{}].file", f.part), "",
                         fmt::format("{}: the fluid part '{}' overlaps the wall part '{}' (geometry[{}]): {} of its "
                                     "{} lattice points lie inside the wall's solid, deeper than dx/2, the first at "
                                     "{}; make the fluid mesh end at the wall's face (a fluid box may overlap walls: "
                                     "it is clipped)",
                                     c.geometry[f.part].path, c.geometry[f.part].name, c.geometry[wall_parts[w]].name,
                                     wall_parts[w], deep, f.end - f.begin, point_text(first)));
    }
  }
}

}  // namespace

Vec3d geometry_lattice_origin(const CaseConfig& c) { return c.domain.min; }

geometry::TriangleMesh load_part(const CaseConfig& c, const GeometrySpec& g, size_t* degenerate_out) {
  geometry::TriangleMesh m;
  try {
    // A height map's solid reaches 2 layers + 1 dx below its lowest point: its base's own
    // layers then stay clear of the surface's (see the wall thickness in the README).
    const int layers = g.layers > 0 ? g.layers : support_layers(c);
    m = geometry::read_mesh(g.path, (2 * layers + 1) * c.dx);
  } catch (const geometry::MeshError& e) {
    throw PartError("file", fmt::format("{}: {}", g.path, e.what()));
  }
  geometry::place(m, geometry::Placement{g.scale, g.rotate, g.translate});
  // Every role needs an inside: the fill counts crossings of the surface.
  const geometry::OpenEdges open = geometry::open_edges(m);
  if (open.count)
    throw PartError("file", fmt::format("{}: the surface is not closed: {} open edge{} (used by an odd number of "
                                        "triangles), the first from {} to {} (case frame); a {} part needs a closed "
                                        "surface to have an inside",
                                        g.path, open.count, open.count == 1 ? "" : "s", point_text(open.first_a),
                                        point_text(open.first_b), g.role));
  // Zero-area triangles are never crossed, so a few are harmless (check counts them); a mesh of
  // nothing else (collinear corners, a polyline exported as triangles) has no surface at all.
  const size_t degenerate = geometry::degenerate_triangles(m);
  if (degenerate_out) *degenerate_out = degenerate;
  if (degenerate == m.size())
    throw PartError("file", fmt::format("{}: the mesh is degenerate: all {} triangle{} have zero area (collinear or "
                                        "repeated corners), so it has no surface to fill or wall",
                                        g.path, m.size(), m.size() == 1 ? "" : "s"));
  const geometry::Bounds b = geometry::bounds(m);
  for (int d = 0; d < 3; ++d)
    if (b.min[d] < c.domain.min[d] || b.max[d] > c.domain.max[d])
      throw PartError(g.translate != Vec3d{0, 0, 0} ? "translate" : "file",
                      fmt::format("{}: the placed mesh {} .. {} does not lie inside the domain {} .. {}", g.path,
                                  point_text(b.min), point_text(b.max), point_text(c.domain.min),
                                  point_text(c.domain.max)));
  return m;
}

GeometryParticles add_geometry_parts(const CaseConfig& c, std::vector<Vec3d>& fluid, std::vector<Vec3d>& boundary,
                                     std::vector<Vec3d>& normal) {
  GeometryParticles r;
  geometry::Lattice lat;
  lat.origin = geometry_lattice_origin(c);
  lat.dx = c.dx;
  for (int d = 0; d < 3; ++d) lat.count[d] = int64_t(lattice_count(c.domain.min[d], c.domain.max[d], c.dx));
  const double cell = c.dx * c.dx * c.dx;
  std::vector<geometry::TriangleMesh> meshes;
  meshes.reserve(c.geometry.size());
  std::vector<size_t> fluid_parts, wall_parts, void_parts;
  std::vector<FluidRange> fluid_from;  // which fluid points each fluid part appended
  // The box walls' particles ([tank], [[wall]]), which lie on lattices of their own: a mesh wall
  // leaves out its points within dx/2 of one of them (an obstacle standing on a box tank's floor).
  const std::vector<Vec3d> box_walls = boundary;
  const NearPoints near_box_wall(box_walls, 0.5 * c.dx);
  for (size_t i = 0; i < c.geometry.size(); ++i) {
    const GeometrySpec& g = c.geometry[i];
    const auto t0 = std::chrono::steady_clock::now();
    size_t degenerate = 0;
    try {
      meshes.push_back(load_part(c, g, &degenerate));
    } catch (const PartError& e) {
      throw InputError(c.source, 0, fmt::format("geometry[{}].{}", i, e.key), "", e.what());
    }
    const geometry::TriangleMesh& m = meshes.back();
    GeometryPartReport rep;
    rep.name = g.name, rep.role = g.role, rep.file = g.path;
    rep.triangles = m.size();
    rep.degenerate_triangles = degenerate;
    rep.mesh_volume = geometry::enclosed_volume(m);
    if (g.role == "wall") {
      const int layers = g.layers > 0 ? g.layers : support_layers(c);
      geometry::WallFill w = geometry::fill_wall(m, lat, layers * c.dx);
      // Overlapping walls (an obstacle standing in a mesh tank's floor) would put two particles
      // on one lattice point: a later wall leaves out what an earlier wall's solid holds.
      std::vector<geometry::RowCrossings> earlier;
      for (size_t k : wall_parts) earlier.emplace_back(meshes[k]);
      keep_if(w.points, &w.normals, [&](const Vec3d& p) {
        for (const auto& e : earlier)
          if (e.inside(p)) return false;
        return !near_box_wall.near(p);
      });
      rep.particles = w.points.size();
      boundary.insert(boundary.end(), w.points.begin(), w.points.end());
      normal.insert(normal.end(), w.normals.begin(), w.normals.end());
      wall_parts.push_back(i);
    } else if (g.role == "fluid") {
      std::vector<geometry::P3> pts = geometry::fill_inside(m, lat);
      std::vector<geometry::RowCrossings> earlier;
      for (size_t k : fluid_parts) earlier.emplace_back(meshes[k]);
      keep_if(pts, nullptr, [&](const Vec3d& p) {
        for (const Box& b : c.fluid)
          if (in_box(p, b)) return false;
        for (const auto& e : earlier)
          if (e.inside(p)) return false;
        return true;
      });
      rep.particles = pts.size();
      if (!pts.empty()) {
        Box col{pts[0], pts[0]};
        for (const Vec3d& p : pts)
          for (int d = 0; d < 3; ++d) col.min[d] = std::min(col.min[d], p[d]), col.max[d] = std::max(col.max[d], p[d]);
        for (int d = 0; d < 3; ++d) col.min[d] -= c.dx / 2, col.max[d] += c.dx / 2;
        r.fluid_columns.push_back(col);
      }
      fluid_from.push_back({fluid.size(), fluid.size() + pts.size(), i});
      fluid.insert(fluid.end(), pts.begin(), pts.end());
      fluid_parts.push_back(i);
    } else {
      void_parts.push_back(i);  // applied below, to the particles of every part
    }
    // A fluid or wall part that holds no lattice point is a mistake (a solid thinner than dx, a
    // mesh in the wrong units, a wall wholly inside an earlier one): stop rather than run without it.
    if (g.role != "void" && rep.particles == 0)
      throw InputError(c.source, 0, fmt::format("geometry[{}].file", i), "",
                       fmt::format("{}: the {} part '{}' holds no lattice point at dx = {:g} (its solid is thinner "
                                   "than dx, in other units than the case (see scale), or wholly inside an earlier "
                                   "{})",
                                   g.path, g.role, g.name, c.dx, g.role == "wall" ? "wall" : "fluid part or box"));
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rep.peak_mib = peak_rss_mib();
    r.parts.push_back(rep);
  }
  // No fluid inside a wall's solid: a fluid box may overlap a mesh tank's walls ("fill up to
  // z = 0.3 inside the tank"); the layers near the surface are removed later (dx/2 of a wall point).
  if (!wall_parts.empty()) {
    std::vector<geometry::RowCrossings> solids;
    for (size_t k : wall_parts) solids.emplace_back(meshes[k]);
    check_fluid_meets_walls(c, meshes, fluid, fluid_from, wall_parts, solids);
    keep_if(fluid, nullptr, [&](const Vec3d& p) {
      for (const auto& s : solids)
        if (s.inside(p)) return false;
      return true;
    });
  }
  for (size_t k : void_parts) {
    const geometry::RowCrossings in(meshes[k]);
    const auto t0 = std::chrono::steady_clock::now();
    r.parts[k].particles = keep_if(fluid, nullptr, [&](const Vec3d& p) { return !in.inside(p); }) +
                           keep_if(boundary, &normal, [&](const Vec3d& p) { return !in.inside(p); });
    r.parts[k].seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.parts[k].peak_mib = peak_rss_mib();
  }
  for (GeometryPartReport& p : r.parts) p.particle_volume = double(p.particles) * cell;
  return r;
}

}  // namespace gridsph
