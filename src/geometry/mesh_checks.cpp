#include "geometry/mesh_checks.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

namespace gridsph::geometry {

OpenEdges open_edges(const TriangleMesh& m) {
  // Undirected edge (lo, hi) -> uses, and the first triangle that used it (for the report order).
  struct Use {
    uint32_t n = 0;
    size_t first = 0;
  };
  std::unordered_map<uint64_t, Use> edges;
  edges.reserve(m.size() * 3 / 2 + 1);
  auto key = [](uint32_t a, uint32_t b) { return uint64_t(std::min(a, b)) << 32 | std::max(a, b); };
  for (size_t t = 0; t < m.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = m.triangles[t][size_t(k)], b = m.triangles[t][size_t((k + 1) % 3)];
      if (a == b) continue;
      auto [it, added] = edges.try_emplace(key(a, b), Use{0, t * 3 + size_t(k)});
      ++it->second.n;
    }
  OpenEdges r;
  size_t first = SIZE_MAX;
  uint64_t first_key = 0;
  for (const auto& [k, u] : edges)
    if (u.n % 2 == 1) {
      ++r.count;
      if (u.first < first) first = u.first, first_key = k;
    }
  if (r.count) {
    r.first_a = m.vertices[uint32_t(first_key >> 32)];
    r.first_b = m.vertices[uint32_t(first_key & 0xffffffffu)];
  }
  return r;
}

double enclosed_volume(const TriangleMesh& m) {
  // About the bounds' centre, so that a mesh far from the origin loses no digits.
  const Bounds b = bounds(m);
  const P3 o{(b.min[0] + b.max[0]) / 2, (b.min[1] + b.max[1]) / 2, (b.min[2] + b.max[2]) / 2};
  double v = 0;
  for (size_t t = 0; t < m.size(); ++t) {
    P3 p[3];
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) p[k][d] = m.corner(t, k)[d] - o[d];
    v += p[0][0] * (p[1][1] * p[2][2] - p[1][2] * p[2][1]) - p[0][1] * (p[1][0] * p[2][2] - p[1][2] * p[2][0]) +
         p[0][2] * (p[1][0] * p[2][1] - p[1][1] * p[2][0]);
  }
  return std::abs(v) / 6;
}

size_t degenerate_triangles(const TriangleMesh& m) {
  size_t n = 0;
  for (size_t t = 0; t < m.size(); ++t) {
    const P3 a = m.corner(t, 0), b = m.corner(t, 1), c = m.corner(t, 2);
    const P3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const P3 x{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    if (x[0] == 0 && x[1] == 0 && x[2] == 0) ++n;
  }
  return n;
}

}  // namespace gridsph::geometry
