#include "geometry/mesh_inside.hpp"

#include <algorithm>
#include <cmath>

namespace gridsph::geometry {

namespace {

// The sign of the edge function of (a, b), corners relative to the query point in (u, v) = (y, z):
// > 0 when the point lies to the left of a -> b. On the edge's line, the tie goes to +1 exactly
// when the edge points up (or, horizontal, to -u): the reversed edge then gets -1.
int edge_sign(const double a[2], const double b[2], double& e) {
  e = a[0] * b[1] - a[1] * b[0];
  if (e > 0) return 1;
  if (e < 0) return -1;
  const double du = b[0] - a[0], dv = b[1] - a[1];
  return (dv > 0 || (dv == 0 && du < 0)) ? 1 : -1;
}

}  // namespace

RowCrossings::RowCrossings(const TriangleMesh& m) : mesh_(m), b_(bounds(m)) {
  // About two triangles a bin for a surface spread evenly over its projection.
  const double n = std::sqrt(double(m.size()) / 2.0);
  nu_ = std::clamp(int(n), 1, 4096);
  nv_ = nu_;
  du_ = std::max((b_.max[1] - b_.min[1]) / nu_, 1e-300);
  dv_ = std::max((b_.max[2] - b_.min[2]) / nv_, 1e-300);
  std::vector<uint32_t> count(size_t(nu_) * size_t(nv_) + 1, 0);
  auto each_bin = [&](size_t t, auto&& f) {
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (int k = 0; k < 3; ++k) {
      const P3 p = m.corner(t, k);
      lo[0] = std::min(lo[0], p[1]), hi[0] = std::max(hi[0], p[1]);
      lo[1] = std::min(lo[1], p[2]), hi[1] = std::max(hi[1], p[2]);
    }
    for (int iv = bin_v(lo[1]); iv <= bin_v(hi[1]); ++iv)
      for (int iu = bin_u(lo[0]); iu <= bin_u(hi[0]); ++iu) f(size_t(iv) * size_t(nu_) + size_t(iu));
  };
  for (size_t t = 0; t < m.size(); ++t) each_bin(t, [&](size_t k) { ++count[k + 1]; });
  for (size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
  start_ = count;
  tri_.resize(count.back());
  for (size_t t = 0; t < m.size(); ++t) each_bin(t, [&](size_t k) { tri_[count[k]++] = uint32_t(t); });
}

int RowCrossings::bin_u(double y) const { return std::clamp(int(std::floor((y - b_.min[1]) / du_)), 0, nu_ - 1); }
int RowCrossings::bin_v(double z) const { return std::clamp(int(std::floor((z - b_.min[2]) / dv_)), 0, nv_ - 1); }

void RowCrossings::crossings(double y, double z, std::vector<double>& xs) const {
  xs.clear();
  if (y < b_.min[1] || y > b_.max[1] || z < b_.min[2] || z > b_.max[2]) return;
  const size_t k = size_t(bin_v(z)) * size_t(nu_) + size_t(bin_u(y));
  for (uint32_t i = start_[k]; i < start_[k + 1]; ++i) {
    const uint32_t t = tri_[i];
    double c[3][2];
    for (int j = 0; j < 3; ++j) {
      const P3& p = mesh_.vertices[mesh_.triangles[t][size_t(j)]];
      c[j][0] = p[1] - y, c[j][1] = p[2] - z;
    }
    double w[3];
    const int s0 = edge_sign(c[1], c[2], w[0]);  // weight of corner 0
    const int s1 = edge_sign(c[2], c[0], w[1]);
    const int s2 = edge_sign(c[0], c[1], w[2]);
    if (s0 != s1 || s1 != s2) continue;
    const double sum = w[0] + w[1] + w[2];
    if (sum == 0) continue;  // a triangle parallel to x (edge-on)
    // Relative to corner 0, so that a face in a plane x = const crosses at exactly that x: the
    // weighted mean of three equal x's, sum(w_j x_j) / sum(w_j), rounds to another x for about a
    // third of the rows, and two parts touching in such a plane then both took, or both left,
    // the lattice points in it (bench/geometry/README.md, box8).
    const double x0 = mesh_.vertices[mesh_.triangles[t][0]][0];
    const double x1 = mesh_.vertices[mesh_.triangles[t][1]][0] - x0, x2 = mesh_.vertices[mesh_.triangles[t][2]][0] - x0;
    xs.push_back(x0 + (w[1] * x1 + w[2] * x2) / sum);
  }
  std::sort(xs.begin(), xs.end());
}

bool RowCrossings::inside_row(const std::vector<double>& xs, double x) {
  return (std::lower_bound(xs.begin(), xs.end(), x) - xs.begin()) % 2 == 1;
}

bool RowCrossings::inside(const P3& p) const {
  std::vector<double> xs;
  crossings(p[1], p[2], xs);
  return inside_row(xs, p[0]);
}

}  // namespace gridsph::geometry
