#include "case/case_limits.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "case/input_error.hpp"
#include "core/grid_frame.hpp"
#include "core/physics/kernel_list.hpp"

namespace gridsph {

namespace {
constexpr double kResolution = 0.1;  // the spacing of representable positions must stay <= dx / 10

// Spacing of representable values of a type with `mantissa` bits at magnitude x.
double spacing(double x, int mantissa) { return std::ldexp(1.0, std::ilogb(std::max(x, 1e-300)) - mantissa + 1); }

int mantissa_of(const std::string& mode) {
  return mode == "single" ? std::numeric_limits<float>::digits : std::numeric_limits<double>::digits;
}

std::string vec_text(const Vec3d& v, int dim) {
  std::string s = "[";
  for (int d = 0; d < dim; ++d) s += (d ? ", " : "") + fmt::format("{}", v[d]);
  return s + "]";
}
}  // namespace

double case_coordinate_extent(const CaseConfig& c) {
  double m = 0;
  for (int d = 0; d < c.dim; ++d)
    m = std::max({m, std::abs(c.domain.min[d] + c.origin[d]), std::abs(c.domain.max[d] + c.origin[d])});
  return m;
}

double largest_coordinate_for(const std::string& mode, double dx) {
  // spacing(x) = 2^(e - p + 1) <= kResolution dx  <=>  x < 2^(e + 1) with e the largest allowed exponent.
  const int p = mantissa_of(mode);
  const int e = int(std::floor(std::log2(kResolution * dx))) + p - 1;
  return std::ldexp(1.0, e + 1);
}

void check_mode_represents_case(const CaseConfig& c, const std::string& mode) {
  const double x = case_coordinate_extent(c);
  const double sp = spacing(x, mantissa_of(mode));
  if (sp <= kResolution * c.dx) return;
  throw InputError(c.source, 0, "case.origin", vec_text(c.origin, c.dim),
                   fmt::format("the case's coordinates reach {:.4g} m, where {} precision resolves positions only to "
                               "{:.3g} m, more than dx/10 = {:.3g} m. The limits at this dx: single |x| < {:.3g} m; "
                               "double, grid and gridf |x| < {:.3g} m (the grid modes form their cell offsets from "
                               "the case's double coordinates)",
                               x, mode, sp, kResolution * c.dx, largest_coordinate_for("single", c.dx),
                               largest_coordinate_for("double", c.dx)));
}

double search_cell_count(const CaseConfig& c, double* per_axis) {
  // The kernel's support (2h or 3h) with the margin, as build_setup sizes the cells.
  const double cell = kernel_support_factor(c.scheme.kernel) * c.h_factor * c.dx * (1 + kCellMargin);
  double total = 1;
  for (int d = 0; d < c.dim; ++d) {
    const double n = std::max(1.0, std::ceil((c.domain.max[d] - c.domain.min[d]) / cell));
    if (per_axis) per_axis[d] = n;
    total *= n;
  }
  return total;
}

}  // namespace gridsph
