#pragma once
// The measurements' per-point and per-particle sums (model/measure_query.hpp), written once for
// both backends: the CPU calls them in OpenMP loops, the CUDA backend one thread per point or per
// particle. A sample point is put into the policy's own position type, so the pair vector to each
// fluid particle is the one the physics uses (in the grid policies: cell difference times the cell
// size plus the offset difference); the sums themselves are in double.
#include <cmath>
#include <cstdint>

#include "core/hd.hpp"
#include "core/neighbour_rows.hpp"
#include "core/particle_view.hpp"
#include "model/measure_query.hpp"

namespace gridsph {

// out[0 .. kPointSums): the sums of one sample point x (absolute), or zeros when x's cell is not
// in `own` (another process measures it) or not in the grid at all.
template <class P, int D, class K>
GRIDSPH_HD void point_sums(const FluidView<P, D>& f, const int32_t* start, const GridFrame<D>& g,
                           const CellBox<D>& own, const K& kern, double mass, const double* x, double* out) {
  for (int k = 0; k < kPointSums; ++k) out[k] = 0;
  Vec<D, double> xd;
  for (int d = 0; d < D; ++d) xd[d] = x[d];
  // Outside the grid in double first: from_double of a far point could overflow a cell index.
  for (int d = 0; d < D; ++d) {
    const double c = floor((xd[d] - g.origin[d]) * g.inv_cell_size);
    if (!(c >= double(own.lo[d]) && c <= double(own.hi[d]))) return;
  }
  const auto pos = P::from_double(xd, g);
  const Vec<D, int32_t> c = P::cell_of(pos, g);
  if (!own.contains(c)) return;  // rounded onto a neighbour's cell: that process measures it
  using Real = typename P::Real;
  for_each_near<P, D>(f, start, g, c, pos, Real(kern.support2), -1, [&](int j, const auto&, Real r2) {
    const double rho = double(f.rho[j]);
    const double vw = mass / rho * double(kern.w(r2));
    out[0] += vw;
    out[1] += vw * double(f.p[j]);
    out[2] += vw * rho;
    for (int d = 0; d < D; ++d) out[3 + d] += vw * double(f.v[d][j]);
  });
}

// The weight of a point y (absolute) in the gate: 0 outside its piece or its slab, else the 1D cubic
// spline of its distance from the plane with support the slab's thickness (h = half_thickness / 2,
// integral 1 across the slab). A smooth weight, because a sharp slab counts whole columns of a
// moving lattice in and out: its sum over a flow would jump by a column's share at every crossing.
template <int D>
GRIDSPH_HD double gate_weight(const FlowGate& gate, const Vec<D, double>& y) {
  double r[3] = {0, 0, 0};
  for (int d = 0; d < D; ++d) r[d] = y[d] - gate.centre[d];
  double n = 0, a = 0, b = 0;
  for (int d = 0; d < D; ++d) n += r[d] * gate.normal[d], a += r[d] * gate.u[d], b += r[d] * gate.w[d];
  const double h = 0.5 * gate.half_thickness;
  const double q = fabs(n) / h;
  if (!(q < 2)) return 0;
  if (gate.radius > 0) {
    if (a * a + b * b > gate.radius * gate.radius) return 0;
  } else if (fabs(a) > gate.half_u || (D == 3 && fabs(b) > gate.half_w)) {
    return 0;
  }
  const double c = 2.0 / (3.0 * h);
  return q < 1 ? c * (1 - 1.5 * q * q + 0.75 * q * q * q) : c * 0.25 * (2 - q) * (2 - q) * (2 - q);
}

// The cells whose particles can lie on a gate (its bounding box), clamped to the grid held here;
// false when none is held.
template <int D>
GRIDSPH_HD bool gate_cells(const FlowGate& gate, const GridFrame<D>& g, Vec<D, int32_t>& lo, Vec<D, int32_t>& hi) {
  for (int d = 0; d < D; ++d) {
    const double ext = gate.half_thickness * fabs(gate.normal[d]) +
                       (gate.radius > 0 ? gate.radius : gate.half_u * fabs(gate.u[d]) + gate.half_w * fabs(gate.w[d]));
    const double l = floor((gate.centre[d] - ext - g.origin[d]) * g.inv_cell_size);
    const double h = floor((gate.centre[d] + ext - g.origin[d]) * g.inv_cell_size);
    lo[d] = int32_t(gmax(l, double(g.first(d))));
    hi[d] = int32_t(gmin(h, double(g.last(d))));
    if (lo[d] > hi[d]) return false;
  }
  return true;
}

// Adds fluid particle i's contribution to gate k's integer sums (slots kGateSums k, +1); a ghost
// adds nothing (its owner counts it). add(slot, value) does the adding (an atomic add on the
// device).
GRIDSPH_HD_CALLS_FUNCTOR
template <class P, int D, class Add>
GRIDSPH_HD void gate_contribution(const FluidView<P, D>& f, int i, const GridFrame<D>& g, const FlowGate& gate, int k,
                                  double mass, Add&& add) {
  if (f.ghost[i]) return;
  const Vec<D, double> y = P::to_double(P::template load<D>(f.x, f.cell, i), g);
  const double w = gate_weight<D>(gate, y);
  if (w == 0) return;
  double vn = 0;
  for (int d = 0; d < D; ++d) vn += double(f.v[d][i]) * gate.normal[d];
  add(kGateSums * k, int64_t(llround(mass / double(f.rho[i]) * vn * w / gate.volume_quantum)));
  add(kGateSums * k + 1, int64_t(llround(mass * vn * w / gate.mass_quantum)));
}

// The particles [b, e) of row `row` of x in the cells lo .. hi (inclusive, held here): a row's
// cells are contiguous in the cell-sorted order.
template <int D>
GRIDSPH_HD void row_in_cells(const GridFrame<D>& g, const int32_t* start, const Vec<D, int32_t>& lo,
                             const Vec<D, int32_t>& hi, int64_t row, int32_t& b, int32_t& e) {
  Vec<D, int32_t> c = lo;
  int64_t r = row;
  for (int d = 1; d < D; ++d) {
    const int64_t n = hi[d] - lo[d] + 1;
    c[d] = lo[d] + int32_t(r % n);
    r /= n;
  }
  c[0] = lo[0];
  b = start[g.linear(c)];
  c[0] = hi[0];
  e = start[g.linear(c) + 1];
}

// body(i) for every particle of row `row` of the cells lo .. hi.
GRIDSPH_HD_CALLS_FUNCTOR
template <int D, class Body>
GRIDSPH_HD void for_each_in_cells(const GridFrame<D>& g, const int32_t* start, const Vec<D, int32_t>& lo,
                                  const Vec<D, int32_t>& hi, int64_t row, Body&& body) {
  int32_t b, e;
  row_in_cells<D>(g, start, lo, hi, row, b, e);
  for (int i = b; i < e; ++i) body(i);
}

template <int D>
GRIDSPH_HD bool in_cells(const Vec<D, int32_t>& c, const Vec<D, int32_t>& lo, const Vec<D, int32_t>& hi) {
  for (int d = 0; d < D; ++d)
    if (c[d] < lo[d] || c[d] > hi[d]) return false;
  return true;
}

// The rows of x in the cells lo .. hi (for for_each_in_cells).
template <int D>
GRIDSPH_HD int64_t rows_in_cells(const Vec<D, int32_t>& lo, const Vec<D, int32_t>& hi) {
  int64_t n = 1;
  for (int d = 1; d < D; ++d) n *= hi[d] - lo[d] + 1;
  return n;
}

}  // namespace gridsph
