#include "geometry/mesh_distance.hpp"

#include <algorithm>
#include <cmath>

namespace gridsph::geometry {

namespace {
P3 sub(const P3& a, const P3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const P3& a, const P3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
P3 along(const P3& a, const P3& u, double s) { return {a[0] + s * u[0], a[1] + s * u[1], a[2] + s * u[2]}; }
}  // namespace

P3 closest_on_triangle(const P3& p, const P3& a, const P3& b, const P3& c) {
  const P3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const P3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return along(a, ab, d1 / (d1 - d3));
  const P3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return along(a, ac, d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return along(b, sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double den = 1 / (va + vb + vc);
  if (!std::isfinite(den)) return a;  // a degenerate triangle: its corners stand for it
  const double v = vb * den, w = vc * den;
  return {a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w, a[2] + ab[2] * v + ac[2] * w};
}

NearSurface::NearSurface(const TriangleMesh& m, double radius) : mesh_(m), radius_(radius) {
  Bounds b = bounds(m);
  double ext = 0;
  for (int d = 0; d < 3; ++d) {
    lo_[d] = b.min[d] - radius;
    ext = std::max(ext, b.max[d] - b.min[d] + 2 * radius);
  }
  // Cells of about the radius, at most 2^22 of them (16 MiB of offsets).
  double vol = 1;
  for (int d = 0; d < 3; ++d) vol *= b.max[d] - b.min[d] + 2 * radius;
  cell_ = std::max({radius, std::cbrt(vol / double(1 << 22)), ext * 1e-9});
  for (int d = 0; d < 3; ++d) n_[d] = std::max(1, int(std::ceil((b.max[d] - b.min[d] + 2 * radius) / cell_)));
  const size_t cells = size_t(n_[0]) * size_t(n_[1]) * size_t(n_[2]);
  std::vector<uint32_t> count(cells + 1, 0);
  auto each_cell = [&](size_t t, auto&& f) {
    int lo[3], hi[3];
    for (int d = 0; d < 3; ++d) {
      double a = 1e300, z = -1e300;
      for (int k = 0; k < 3; ++k) a = std::min(a, m.corner(t, k)[d]), z = std::max(z, m.corner(t, k)[d]);
      lo[d] = std::clamp(int(std::floor((a - radius - lo_[d]) / cell_)), 0, n_[d] - 1);
      hi[d] = std::clamp(int(std::floor((z + radius - lo_[d]) / cell_)), 0, n_[d] - 1);
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) f((size_t(k) * size_t(n_[1]) + size_t(j)) * size_t(n_[0]) + size_t(i));
  };
  for (size_t t = 0; t < m.size(); ++t) each_cell(t, [&](size_t k) { ++count[k + 1]; });
  for (size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
  start_ = count;
  tri_.resize(count.back());
  for (size_t t = 0; t < m.size(); ++t) each_cell(t, [&](size_t k) { tri_[count[k]++] = uint32_t(t); });
}

bool NearSurface::cell_of(const P3& p, size_t& k) const {
  int i[3];
  for (int d = 0; d < 3; ++d) {
    const double f = std::floor((p[d] - lo_[d]) / cell_);
    if (!(f >= 0 && f < n_[d])) return false;
    i[d] = int(f);
  }
  k = (size_t(i[2]) * size_t(n_[1]) + size_t(i[1])) * size_t(n_[0]) + size_t(i[0]);
  return true;
}

bool NearSurface::nearest(const P3& p, P3& q, double& distance) const {
  size_t k;
  if (!cell_of(p, k)) return false;
  double best = radius_ * radius_;
  bool found = false;
  for (uint32_t i = start_[k]; i < start_[k + 1]; ++i) {
    const uint32_t t = tri_[i];
    const P3 c = closest_on_triangle(p, mesh_.corner(t, 0), mesh_.corner(t, 1), mesh_.corner(t, 2));
    const P3 d = sub(c, p);
    const double r2 = dot(d, d);
    if (r2 <= best) best = r2, q = c, found = true;
  }
  if (found) distance = std::sqrt(best);
  return found;
}

}  // namespace gridsph::geometry
