#include "view/vertex_fill.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gridsph::view {

FieldRange fill_vertices(const Snapshot& s, ColorField f, const std::vector<double>& distance,
                         const double origin[3], std::vector<float>& out) {
  const size_t n = s.size();
  if (f == ColorField::distance && distance.size() != n)
    throw std::invalid_argument("colouring by distance needs double's positions (a compare folder)");
  out.resize(kFloatsPerVertex * n);
  for (size_t i = 0; i < n; ++i) {
    float* v = &out[kFloatsPerVertex * i];
    for (int d = 0; d < 3; ++d) v[d] = float(s.pos[3 * i + d] - origin[d]);
    double val = 0;
    if (i < s.n_fluid) {
      switch (f) {
        case ColorField::speed: {
          const double* u = &s.vel[3 * i];
          val = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
          break;
        }
        case ColorField::pressure: val = s.p[i]; break;
        case ColorField::density: val = s.rho[i]; break;
        case ColorField::distance: val = distance[i]; break;
      }
    }
    v[3] = float(val);
  }
  return field_range(f, out.data() + 3, s.n_fluid, kFloatsPerVertex);
}

void bounding_box(const Snapshot& s, double lo[3], double hi[3]) {
  for (int d = 0; d < 3; ++d) {
    lo[d] = INFINITY;
    hi[d] = -INFINITY;
  }
  for (size_t i = 0; i < s.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], s.pos[3 * i + d]);
      hi[d] = std::max(hi[d], s.pos[3 * i + d]);
    }
  if (s.size() == 0)
    for (int d = 0; d < 3; ++d) lo[d] = hi[d] = 0;
}

long long count_outside(const Snapshot& s, const double lo[3], const double hi[3]) {
  long long c = 0;
  for (size_t i = 0; i < s.size(); ++i)
    for (int d = 0; d < s.dim; ++d)
      if (!(s.pos[3 * i + d] >= lo[d] && s.pos[3 * i + d] <= hi[d])) {
        ++c;
        break;
      }
  return c;
}

}  // namespace gridsph::view
