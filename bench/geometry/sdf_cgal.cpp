// CGAL's answer to issue 29: an AABB tree over the mesh's faces, Side_of_triangle_mesh for
// inside (ray casting with exact predicates), closest_point for the wall vectors.
//
// Kernel: Exact_predicates_inexact_constructions_kernel, the one CGAL's documentation pairs with
// Side_of_triangle_mesh; with Simple_cartesian<double> the ray/triangle tests are plain floating
// point and lattice points in a mesh's planes would be decided by rounding.
//
// Threads: the tree is built before the parallel loops (build() and accelerate_distance_queries()
// here, not lazily inside a query). Side_of_triangle_mesh::operator() and AABB_tree's queries are
// const and keep no shared mutable state once built (the lazy build is guarded by a mutex when
// CGAL_HAS_THREADS, the random ray generator is local to the call), so the loops are OpenMP
// parallel over z layers.
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <cmath>

#include "sdf_common.hpp"

namespace sdfbench {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using Side = CGAL::Side_of_triangle_mesh<Mesh, K>;
using Tree = Side::AABB_tree;
}  // namespace

Result run_cgal(const TriangleMesh& m, const Grid& g, double thickness) {
  Result r;
  r.inside.assign(g.size(), 0);

  // Build: the Surface_mesh from the same vertices and triangles (CGAL's own structure), then the tree.
  Stopwatch clock;
  Mesh sm;
  std::vector<Mesh::Vertex_index> v;
  v.reserve(m.vertices.size());
  for (const P3& p : m.vertices) v.push_back(sm.add_vertex(K::Point_3(p[0], p[1], p[2])));
  size_t rejected = 0;  // faces Surface_mesh refuses (non-manifold or inconsistently oriented)
  for (const auto& t : m.triangles)
    if (sm.add_face(v[t[0]], v[t[1]], v[t[2]]) == Mesh::null_face()) ++rejected;
  Tree tree(faces(sm).first, faces(sm).second, sm);
  tree.build();
  const Side side(tree);
  r.build_time = clock.lap();

  size_t border = 0;
  for (auto h : halfedges(sm))
    if (sm.is_border(h)) ++border;
  r.open_report = CGAL::is_closed(sm) ? "closed" : "open: is_closed false, " + std::to_string(border) + " border halfedges";
  if (rejected) r.notes += std::to_string(rejected) + " faces rejected by Surface_mesh; ";

  size_t on_boundary = 0;
  clock.lap();
#pragma omp parallel for schedule(dynamic) reduction(+ : on_boundary)
  for (int64_t k = 0; k < g.n[2]; ++k)
    for (int64_t j = 0; j < g.n[1]; ++j)
      for (int64_t i = 0; i < g.n[0]; ++i) {
        const P3 p = g.point(i, j, k);
        const CGAL::Bounded_side s = side(K::Point_3(p[0], p[1], p[2]));
        // A point on the surface counts as solid, as a wall particle on the wall's plane would.
        if (s == CGAL::ON_BOUNDARY) ++on_boundary;
        r.inside[g.index(i, j, k)] = s != CGAL::ON_UNBOUNDED_SIDE;
      }
  r.inside_time = clock.lap();
  if (on_boundary) r.notes += std::to_string(on_boundary) + " ON_BOUNDARY (counted inside); ";

  // Wall: closest_point for the inside points; a box query first skips the points farther than
  // the thickness from every triangle's box, the cheap rejection a user would write.
  clock.lap();
  tree.accelerate_distance_queries();
  std::vector<std::vector<size_t>> idx(size_t(g.n[2]));
  std::vector<std::vector<P3>> vec(size_t(g.n[2]));
#pragma omp parallel for schedule(dynamic)
  for (int64_t k = 0; k < g.n[2]; ++k)
    for (int64_t j = 0; j < g.n[1]; ++j)
      for (int64_t i = 0; i < g.n[0]; ++i) {
        const size_t n = g.index(i, j, k);
        if (!r.inside[n]) continue;
        const P3 p = g.point(i, j, k);
        const CGAL::Bbox_3 box(p[0] - thickness, p[1] - thickness, p[2] - thickness, p[0] + thickness, p[1] + thickness,
                               p[2] + thickness);
        if (!tree.do_intersect(box)) continue;
        const K::Point_3 q = tree.closest_point(K::Point_3(p[0], p[1], p[2]));
        const P3 d{q.x() - p[0], q.y() - p[1], q.z() - p[2]};
        if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > thickness * thickness) continue;
        idx[size_t(k)].push_back(n);
        vec[size_t(k)].push_back(d);
      }
  for (size_t k = 0; k < idx.size(); ++k) {
    r.wall_index.insert(r.wall_index.end(), idx[k].begin(), idx[k].end());
    r.wall_vec.insert(r.wall_vec.end(), vec[k].begin(), vec[k].end());
  }
  r.layer_time = clock.lap();
  return r;
}

}  // namespace sdfbench
