#include "geometry/mesh_transform.hpp"

#include <cmath>
#include <numbers>

namespace gridsph::geometry {

namespace {
using M3 = std::array<P3, 3>;
M3 mul(const M3& a, const M3& b) {
  M3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}
M3 axis_rotation(int axis, double deg) {
  const double a = deg * std::numbers::pi / 180, c = std::cos(a), s = std::sin(a);
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  M3 r{};
  r[axis][axis] = 1;
  r[u][u] = c, r[u][v] = -s, r[v][u] = s, r[v][v] = c;
  return r;
}
}  // namespace

void place(TriangleMesh& m, const Placement& p) {
  const bool rotated = p.rotate_deg[0] != 0 || p.rotate_deg[1] != 0 || p.rotate_deg[2] != 0;
  const M3 R = mul(axis_rotation(2, p.rotate_deg[2]), mul(axis_rotation(1, p.rotate_deg[1]), axis_rotation(0, p.rotate_deg[0])));
  for (P3& v : m.vertices) {
    P3 s{v[0] * p.scale, v[1] * p.scale, v[2] * p.scale};
    if (rotated) {
      P3 r{0, 0, 0};
      for (int i = 0; i < 3; ++i) r[i] = R[i][0] * s[0] + R[i][1] * s[1] + R[i][2] * s[2];
      s = r;
    }
    for (int d = 0; d < 3; ++d) v[d] = s[d] + p.translate[d];
  }
}

}  // namespace gridsph::geometry
