#pragma once
// The dam break's gauges of the fluid as a whole (FluidTotals in model/measure_query.hpp), one own
// fluid particle at a time, written once for both backends: the CPU calls it in an OpenMP loop,
// the CUDA backend in a grid-stride kernel.
//
// Why integers: a sum of doubles depends on its order, and the order differs between thread
// counts, processes and backends. Each term is cut into kTotalLimbs integers (a top limb in units
// of 2^e, then 30 bits per limb below it, the last rounded: a resolution of 2^(e - 60)), which add
// up exactly in any order. The maxima are exact in any order as they are.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "core/hd.hpp"
#include "core/neighbour_rows.hpp"
#include "core/particle_view.hpp"
#include "model/measure_query.hpp"

namespace gridsph {

constexpr int kLimbBits = 30;

// v as kTotalLimbs integers in units of 2^e, 2^(e - 30), 2^(e - 60), all of v's sign (|v| is cut,
// then each limb negated: exact to the last unit for either sign); the top limb is clamped to
// 2^31 (a term that large means the run has blown up), so that 2^30 terms cannot overflow.
GRIDSPH_HD void split_exact(double v, int e, int64_t* limb) {
  const double lim = 2147483648.0;
  double u = ldexp(fabs(v), -e);
  if (!(u < lim)) u = lim;  // NaN too
  const double top = floor(u);
  limb[0] = int64_t(top);
  double r = u - top;
  for (int k = 1; k < kTotalLimbs; ++k) {
    r = ldexp(r, kLimbBits);
    if (k + 1 < kTotalLimbs) {
      const double t = floor(r);
      limb[k] = int64_t(t);
      r -= t;
    } else {
      limb[k] = int64_t(llround(r));
    }
  }
  if (v < 0)
    for (int k = 0; k < kTotalLimbs; ++k) limb[k] = -limb[k];
}

// The sum of the terms whose limbs were added up (host side).
inline double join_exact(const int64_t* limb, int e) {
  double v = 0;
  for (int k = kTotalLimbs - 1; k >= 0; --k) v += std::ldexp(double(limb[k]), e - kLimbBits * k);
  return v;
}

// A double as an unsigned key of the same order (for atomicMax); key 0 is below every value.
GRIDSPH_HD uint64_t max_key(double v) {
  uint64_t b;
  memcpy(&b, &v, sizeof b);
  return (b >> 63) ? ~b : b | (uint64_t(1) << 63);
}
inline double key_value(uint64_t k) {
  if (k == 0) return -std::numeric_limits<double>::infinity();
  const uint64_t b = (k >> 63) ? k & ~(uint64_t(1) << 63) : ~k;
  double v;
  std::memcpy(&v, &b, sizeof v);
  return v;
}

// The case-frame position of fluid particle i, in double (unused axes 0).
template <class P, int D>
GRIDSPH_HD void case_position(const FluidView<P, D>& f, const GridFrame<D>& g, const FluidTotals& q, int i,
                              double* x) {
  const Vec<D, double> a = P::to_double(P::template load<D>(f.x, f.cell, i), g);
  for (int d = 0; d < 3; ++d) x[d] = d < D ? a[d] - q.origin[d] : 0.0;
}

// Whether fluid particle i (case-frame position xi) has q.need fluid neighbours, ghosts included,
// within the kernel's support: the search stops once it has them.
template <class P, int D>
GRIDSPH_HD bool non_stray(const FluidView<P, D>& f, const int32_t* start, const GridFrame<D>& g, const FluidTotals& q,
                          int i, const double* xi) {
  if (q.need <= 0) return true;
  const Vec<D, int32_t> c = P::cell_of(P::template load<D>(f.x, f.cell, i), g);
  const RowRanges<D> rows = candidate_rows<D>(g, c, start);
  int n = 0;
  for (int r = 0; r < rows.count; ++r)
    for (int j = rows.begin[r]; j < rows.end[r]; ++j) {
      if (j == i) continue;
      double xj[3];
      case_position<P, D>(f, g, q, j, xj);
      double r2 = 0;
      for (int d = 0; d < D; ++d) r2 += (xj[d] - xi[d]) * (xj[d] - xi[d]);
      if (r2 < q.support2 && ++n >= q.need) return true;
    }
  return false;
}

// Fluid particle i's share of the totals: add(slot, limb) for the sums (kTotalSums slots),
// max(k, value) for the front (k = 0) and the column top (k = 1). A ghost adds nothing (its owner
// counts it).
GRIDSPH_HD_CALLS_FUNCTOR
template <class P, int D, class Max, class Add>
GRIDSPH_HD void totals_contribution(const FluidView<P, D>& f, const int32_t* start, const GridFrame<D>& g,
                                    const FluidTotals& q, int i, Max&& max, Add&& add) {
  if (f.ghost[i]) return;
  double x[3];
  case_position<P, D>(f, g, q, i, x);
  double v2 = 0;
  for (int d = 0; d < D; ++d) v2 += double(f.v[d][i]) * double(f.v[d][i]);
  int64_t limb[kTotalLimbs];
  split_exact(0.5 * q.mass * v2, q.energy_exp, limb);
  for (int k = 0; k < kTotalLimbs; ++k) add(k, limb[k]);
  for (int a = 0; a < 3; ++a) {
    if (a >= D) break;
    split_exact(x[a], q.position_exp, limb);
    for (int k = 0; k < kTotalLimbs; ++k) add(kTotalLimbs * (1 + a) + k, limb[k]);
  }
  add(4 * kTotalLimbs, 1);
  if (!non_stray<P, D>(f, start, g, q, i, x)) return;  // a droplet or a splash
  max(0, x[0]);
  if (x[0] >= q.column_lo && x[0] <= q.column_hi) max(1, x[D - 1]);
}

}  // namespace gridsph
