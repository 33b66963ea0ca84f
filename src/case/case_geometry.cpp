#include "case/case_geometry.hpp"

#include <algorithm>
#include <cmath>

#include <unistd.h>

#include "core/physics/kernel_list.hpp"

namespace gridsph {

double lattice_count(double lo, int first, double hi, double dx) {
  // Point i is lo + (i + 0.5) dx; count i = first .. first + n - 1 with the point < hi.
  if (!(dx > 0) || !(lo + (first + 0.5) * dx < hi)) return 0;
  double n = std::max(1.0, std::floor((hi - lo) / dx - 0.5) - first);
  if (n > 1e15) return n;  // far beyond any memory; exactness no longer matters
  // Fix up the rounding of the division against the builder's own test p < hi.
  while (lo + (first + n + 0.5) * dx < hi) n += 1;
  while (n > 1 && !(lo + (first + n - 0.5) * dx < hi)) n -= 1;
  return n;
}

double lattice_count(double lo, double hi, double dx) { return lattice_count(lo, 0, hi, dx); }

int tank_layers(const CaseConfig& c) {
  if (c.tank && c.tank->layers > 0) return c.tank->layers;
  return support_layers(c);
}

int support_layers(const CaseConfig& c) {
  // support/dx = support_factor * h_factor (the kernel's support: 2h or 3h); a relative hair
  // keeps 2*1.5 = 3 from becoming 4 through rounding.
  return int(std::ceil(kernel_support_factor(c.scheme.kernel) * c.h_factor * (1 - 1e-12)));
}

namespace {
double box_count(const Box& b, int dim, double dx) {
  double n = 1;
  for (int d = 0; d < dim; ++d) n *= lattice_count(b.min[d], b.max[d], dx);
  return n;
}
}  // namespace

double estimate_particle_count(const CaseConfig& c) {
  double n = 0;
  for (const Box& b : c.fluid) n += box_count(b, c.dim, c.dx);
  for (const Box& b : c.walls) n += box_count(b, c.dim, c.dx);
  if (c.tank) {  // the tank's lattice continued L layers out, minus its inner points
    const int L = tank_layers(c);
    double outer = 1, inner = 1;
    for (int d = 0; d < c.dim; ++d) {
      outer *= lattice_count(c.tank->inner.min[d], -L, c.tank->inner.max[d] + L * c.dx, c.dx);
      inner *= lattice_count(c.tank->inner.min[d], c.tank->inner.max[d], c.dx);
    }
    n += outer - inner;
  }
  return n;
}

double available_memory_bytes() {
  long pages = sysconf(_SC_AVPHYS_PAGES);
  long page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 1e300;  // unknown: do not refuse
  return double(pages) * double(page);
}

}  // namespace gridsph
