#include "geometry/lattice_fill.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/mesh_distance.hpp"
#include "geometry/mesh_inside.hpp"

namespace gridsph::geometry {

namespace {

// Index range [lo, hi) of the lattice points on axis d within [a, b].
void index_range(const Lattice& l, int d, double a, double b, int64_t& lo, int64_t& hi) {
  lo = std::max<int64_t>(0, int64_t(std::ceil((a - l.origin[d]) / l.dx - 0.5)));
  hi = std::min<int64_t>(l.count[d], int64_t(std::floor((b - l.origin[d]) / l.dx - 0.5)) + 1);
  if (hi < lo) hi = lo;
}

// Calls keep(p, out_k) for each lattice point inside the mesh, one z-layer k per task; the
// per-layer outputs are joined in order.
template <class Out, class Keep>
std::vector<Out> each_inside(const TriangleMesh& m, const Lattice& l, Keep&& keep) {
  const Bounds b = bounds(m);
  int64_t lo[3], hi[3];
  for (int d = 0; d < 3; ++d) index_range(l, d, b.min[d], b.max[d], lo[d], hi[d]);
  const RowCrossings rows(m);
  std::vector<Out> layer(size_t(hi[2] - lo[2]));
#pragma omp parallel for schedule(dynamic)
  for (int64_t k = lo[2]; k < hi[2]; ++k) {
    std::vector<double> xs;
    Out& out = layer[size_t(k - lo[2])];
    for (int64_t j = lo[1]; j < hi[1]; ++j) {
      const P3 row = l.point(0, j, k);
      rows.crossings(row[1], row[2], xs);
      if (xs.empty()) continue;
      size_t c = 0;  // crossings below the current x
      for (int64_t i = lo[0]; i < hi[0]; ++i) {
        const P3 p = l.point(i, j, k);
        while (c < xs.size() && xs[c] < p[0]) ++c;
        if (c % 2 == 1) keep(p, out);
      }
    }
  }
  return layer;
}

// The layers' vectors (field(layer)) one after the other, copied in parallel into their places
// and each freed once copied: the order is the layers', whatever the threads, and the peak holds
// the result and what is left of the layers rather than a growing vector's doubling.
template <class Layer, class Field>
std::vector<P3> join(std::vector<Layer>& layers, Field&& field) {
  std::vector<size_t> at(layers.size() + 1, 0);
  for (size_t k = 0; k < layers.size(); ++k) at[k + 1] = at[k] + field(layers[k]).size();
  std::vector<P3> r(at.back());
#pragma omp parallel for schedule(dynamic)
  for (size_t k = 0; k < layers.size(); ++k) {
    std::vector<P3>& v = field(layers[k]);
    std::copy(v.begin(), v.end(), r.begin() + std::ptrdiff_t(at[k]));
    std::vector<P3>().swap(v);
  }
  return r;
}

}  // namespace

std::vector<P3> fill_inside(const TriangleMesh& m, const Lattice& l) {
  auto layers = each_inside<std::vector<P3>>(m, l, [](const P3& p, std::vector<P3>& out) { out.push_back(p); });
  return join(layers, [](std::vector<P3>& v) -> std::vector<P3>& { return v; });
}

WallFill fill_wall(const TriangleMesh& m, const Lattice& l, double thickness) {
  const NearSurface near(m, thickness);
  auto layers = each_inside<WallFill>(m, l, [&](const P3& p, WallFill& out) {
    P3 q;
    double dist;
    if (!near.nearest(p, q, dist)) return;
    out.points.push_back(p);
    out.normals.push_back({q[0] - p[0], q[1] - p[1], q[2] - p[2]});
  });
  WallFill r;
  r.normals = join(layers, [](WallFill& w) -> std::vector<P3>& { return w.normals; });
  r.points = join(layers, [](WallFill& w) -> std::vector<P3>& { return w.points; });
  return r;
}

}  // namespace gridsph::geometry
