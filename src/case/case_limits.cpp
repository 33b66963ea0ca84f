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

double search_cell_size(const CaseConfig& c) {
  const double h = c.h_factor * c.dx;  // as build_setup has always formed it: the paper's frames stay bit for bit
  const double cell = kernel_support_factor(c.scheme.kernel) * h * (1 + kCellMargin);
  for (int d = 0; d < c.dim; ++d) {
    if (!c.periodic[size_t(d)]) continue;
    const double L = c.domain.max[d] - c.domain.min[d];
    const double n = std::floor(L / cell);
    return n >= 1 ? L / n : cell;  // the first periodic axis sets it
  }
  return cell;
}

int search_cells_on(const CaseConfig& c, int d, double cell) {
  const double L = c.domain.max[d] - c.domain.min[d];
  if (c.periodic[size_t(d)]) return std::max(1, int(std::llround(L / cell)));
  return std::max(1, int(std::ceil(L / cell)));
}

std::string periodic_problem(const CaseConfig& c, int d) {
  const double L = c.domain.max[d] - c.domain.min[d];
  const double in_dx = L / c.dx, cell = search_cell_size(c), in_cells = L / cell;
  const double support = kernel_support_factor(c.scheme.kernel) * c.h_factor * c.dx;
  if (std::abs(in_dx - std::round(in_dx)) > 1e-6)
    return fmt::format("the domain's length along it ({} m) must be a whole number of dx = {} m (it is {:.6g} dx), so "
                       "that the particle lattice continues across the wrap", L, c.dx, in_dx);
  if (in_cells < 2.5)
    return fmt::format("the domain's length along it ({} m) must be at least 3 kernel supports ({:.4g} m)", L,
                       3 * support);
  if (std::abs(in_cells - std::round(in_cells)) > 1e-9 * in_cells)
    return fmt::format("the domain's length along it ({} m) must be a whole number of search cells of {:.6g} m (the "
                       "first periodic axis' length divided into cells of at least the kernel's support); it is "
                       "{:.6g} cells: make the periodic lengths multiples of a common length",
                       L, cell, in_cells);
  if (c.tank) return "a [tank] has walls across every horizontal axis: build the walls with [[wall]] boxes instead";
  return {};
}

double search_cell_count(const CaseConfig& c, double* per_axis) {
  // The cells as build_setup sizes them.
  const double cell = search_cell_size(c);
  double total = 1;
  for (int d = 0; d < c.dim; ++d) {
    const double n = search_cells_on(c, d, cell);
    if (per_axis) per_axis[d] = n;
    total *= n;
  }
  return total;
}

}  // namespace gridsph
