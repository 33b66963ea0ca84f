#pragma once
// The force of the fluid on a part of the walls ([[measure.force]], model/measure_query.hpp),
// written once for both backends: per owned fluid particle i, its pairs with the boundary
// particles of each part, through the same per-pair functions its force pass calls (the paper's
// wall_pair, interaction.hpp; the configurable scheme's scheme_wall_pair or scheme_dbc_pair,
// scheme_terms.hpp), so the measured force is the one the fluid feels, with the sign turned:
// the wall particle j gets -m (s r_ij + lam v_ij). Each pair's force and moment are rounded to
// whole quanta (an integer sum, the same in any order).
#include <cmath>
#include <cstdint>

#include "core/constants.hpp"
#include "core/hd.hpp"
#include "core/interaction.hpp"
#include "core/neighbour_rows.hpp"
#include "core/particle_view.hpp"
#include "core/physics/scheme_gather.hpp"
#include "core/physics/scheme_terms.hpp"
#include "model/measure_query.hpp"

namespace gridsph {

template <int D>
GRIDSPH_HD bool in_part(const ForcePart& part, const Vec<D, double>& y) {
  for (int d = 0; d < D; ++d)
    if (!(y[d] >= part.lo[d] && y[d] <= part.hi[d])) return false;
  return true;
}

// The cells whose fluid particles can have a pair with the part: its box and one cell around,
// clamped to the grid held here; false when none is held.
template <int D>
GRIDSPH_HD bool part_cells(const ForcePart& part, const GridFrame<D>& g, Vec<D, int32_t>& lo, Vec<D, int32_t>& hi) {
  for (int d = 0; d < D; ++d) {
    const double l = floor((part.lo[d] - g.origin[d]) * g.inv_cell_size) - 1;
    const double h = floor((part.hi[d] - g.origin[d]) * g.inv_cell_size) + 1;
    lo[d] = int32_t(gmax(l, double(g.first(d))));
    hi[d] = int32_t(gmin(h, double(g.last(d))));
    if (lo[d] > hi[d]) return false;
  }
  return true;
}

// Fluid particle i's pairs with part k's boundary particles, added to its slots kPartSums k ..
// (add(slot, value): an atomic add on the device). paper: the run has the paper's scheme (kc's
// wall_pair), else the configurable one (st's).
GRIDSPH_HD_CALLS_FUNCTOR
template <class P, int D, class K, class Add>
GRIDSPH_HD void wall_force_contribution(int i, const FluidView<P, D>& f, const BoundaryView<P, D>& b,
                                        const int32_t* bstart, const GridFrame<D>& g, const K& kern,
                                        const Constants<typename P::Real, D>& kc,
                                        const SchemeTerms<typename P::Real, D>& st, int paper, const ForcePart& part,
                                        int k, double mass, Add&& add) {
  using Real = typename P::Real;
  if (f.ghost[i] || b.n == 0) return;
  const Vec<D, int32_t> ci = g.unlinear(f.lin[i]);
  const auto pos_i = P::template load<D>(f.x, f.cell, i);
  Vec<D, typename P::Vel> v_i;
  for (int d = 0; d < D; ++d) v_i[d] = f.v[d][i];
  const Real rho_i = f.rho[i], pr_i = pressure_term(rho_i, f.p[i]);
  const Real c_i = paper ? kc.eos.sound_speed(rho_i) : st.eos.sound_speed(rho_i);
  const Real reach2 = paper ? kc.kernel.support2 : st.wall_reach2(Real(kern.support2));
  for_each_near<P, D>(b, bstart, g, ci, pos_i, reach2, -1, [&](int j, const auto& rij, Real r2) {
    const Vec<D, double> y = P::to_double(P::template load<D>(b.x, b.cell, j), g);
    if (!in_part<D>(part, y)) return;
    Real a[D];
    if (paper) {  // as force_of's wall loop
      Real vr = Real(0);
      for (int d = 0; d < D; ++d) vr += Real(v_i[d]) * rij[d];
      Real s, amu;
      wall_pair<Real, D>(kc, rho_i, pr_i, c_i, r2, vr, s, amu);
      for (int d = 0; d < D; ++d) a[d] = s * rij[d];
    } else {  // scheme_force_of's wall neighbour
      Real vij[D];
      const auto t = scheme_wall_neighbour<P, D>(st, kern, b, j, v_i, rij, r2, rho_i, pr_i, c_i, vij);
      for (int d = 0; d < D; ++d) a[d] = t.s * rij[d] + t.lam * vij[d];
    }
    double fj[3] = {0, 0, 0};
    for (int d = 0; d < D; ++d) fj[d] = -mass * double(a[d]);
    double r[3] = {0, 0, 0};
    for (int d = 0; d < D; ++d) r[d] = y[d] - part.about[d];
    const double m[3] = {r[1] * fj[2] - r[2] * fj[1], r[2] * fj[0] - r[0] * fj[2], r[0] * fj[1] - r[1] * fj[0]};
    for (int d = 0; d < 3; ++d) {
      const int64_t q = int64_t(llround(fj[d] / part.force_quantum));
      if (q != 0) add(kPartSums * k + d, q);
      const int64_t qm = int64_t(llround(m[d] / part.moment_quantum));
      if (qm != 0) add(kPartSums * k + 3 + d, qm);
    }
  });
}

}  // namespace gridsph
