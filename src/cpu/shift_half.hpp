#pragma once
// Particle shifting's sums on the CPU (core/physics/shifting.hpp): grad C and div r of every
// fluid particle, each fluid-fluid pair once through the half-stencil driver and SIMD row chunks
// of the other sweeps (half_stencil.hpp: its share added to both particles into the own /
// from-previous-layer accumulators, so the sums are bit-identical for any thread count); the
// wall neighbours are i's alone.
#include "core/physics/shifting.hpp"
#include "cpu/half_stencil.hpp"

namespace gridsph::cpu {

// The accumulators of the sweep (all zero on entry): grad C per axis, div r and the velocity
// gradient (gv[a D + b] = dv_a/dx_b, over the fluid neighbours).
template <class Real, int D>
struct ShiftSums {
  Split<Real> g[D];
  Split<Real> div;
  Split<Real> gv[D * D];
};

template <class P, class K, int D>
inline void shift_half(int i, const CellRows<D>& rows, const FluidView<P, D>& f, const typename P::Real* inv_rho,
                       const ShiftSums<typename P::Real, D>& out, const BoundaryView<P, D>& b, const GridFrame<D>& g,
                       const K& kern_ref, const ShiftTerms<typename P::Real, D>& kref) {
  using Real = typename P::Real;
  constexpr int W = P::cpu_lanes;
  const K kern = kern_ref;
  const ShiftTerms<Real, D> k = kref;
  const auto pos_i = P::template load<D>(f.x, f.cell, i);
  const PositionArrays<P, D> fp(f), bp(b);  // locals: plain vector loads, not gathers (half_stencil.hpp)
  const Real vol_i = k.mass * inv_rho[i];
  const Real far = Real(4) * kern.support2;
  const Real reach2 = kern.support2;
  Vec<D, typename P::Vel> v_i;
  for (int d = 0; d < D; ++d) v_i[d] = f.v[d][i];
  Real mine_g[D][W] = {};
  Real mine_div[W] = {};
  Real mine_gv[D * D][W] = {};
  auto near = [&](const auto& x, const auto& cell, int j) GRIDSPH_LANE_INLINE {
    const auto rij = P::pair_vector(pos_i, P::template load<D>(x, cell, j), g);
    return dot(rij, rij) < reach2;
  };
  auto fluid = [&](int jb, int je, bool next_layer) {
    Real* g_j[D];
    Real* gv_j[D * D];
    for (int d = 0; d < D; ++d) g_j[d] = out.g[d].target(next_layer);
    for (int e = 0; e < D * D; ++e) gv_j[e] = out.gv[e].target(next_layer);
    Real* const div_j = out.div.target(next_layer);
    for_row_chunks_near<W>(jb, je, f.n, [&](int, int j) GRIDSPH_LANE_INLINE { return near(fp.x, fp.cell, j); },
                           [&](int l, int j, bool valid) GRIDSPH_LANE_INLINE {
      const auto rij = P::pair_vector(pos_i, P::template load<D>(fp.x, fp.cell, j), g);
      const Real r2 = valid ? dot(rij, rij) : far;
      Vec<D, Real> rv;
      for (int d = 0; d < D; ++d) rv[d] = Real(rij[d]);
      Real pg[D], pd, dv[D], pv[D * D];
      concentration_pair<Real, D>(kern.grad_factor(r2), rv, r2, pg, pd);
      for (int d = 0; d < D; ++d) dv[d] = Real(f.v[d][j] - v_i[d]);
      velocity_gradient_pair<Real, D>(pg, dv, pv);
      const Real vol_j = k.mass * inv_rho[j];
      for (int d = 0; d < D; ++d) mine_g[d][l] += vol_j * pg[d];
      mine_div[l] += vol_j * pd;
      for (int e = 0; e < D * D; ++e) mine_gv[e][l] += vol_j * pv[e];
      if (valid) {  // j's share: F r_ji = -F r_ij, the same -F r^2 and velocity product, times V_i
        for (int d = 0; d < D; ++d) g_j[d][j] -= vol_i * pg[d];
        div_j[j] += vol_i * pd;
        for (int e = 0; e < D * D; ++e) gv_j[e][j] += vol_i * pv[e];
      }
    });
  };
  fluid(i + 1, rows.own_end, false);
  for (int r = 0; r < rows.rest.count; ++r) fluid(rows.rest.begin[r], rows.rest.end[r], rows.rest.next_layer[r]);
  for (int r = 0; r < rows.wall.count; ++r)
    for_row_chunks_near<W>(rows.wall.begin[r], rows.wall.end[r], b.n,
                           [&](int, int j) GRIDSPH_LANE_INLINE { return near(bp.x, bp.cell, j); },
                           [&](int l, int j, bool valid) GRIDSPH_LANE_INLINE {
      const auto rij = P::pair_vector(pos_i, P::template load<D>(bp.x, bp.cell, j), g);
      const Real r2 = valid ? dot(rij, rij) : far;
      Vec<D, Real> rv;
      for (int d = 0; d < D; ++d) rv[d] = Real(rij[d]);
      Real pg[D], pd;
      concentration_pair<Real, D>(kern.grad_factor(r2), rv, r2, pg, pd);
      for (int d = 0; d < D; ++d) mine_g[d][l] += k.wall_vol * pg[d];
      mine_div[l] += k.wall_vol * pd;
    });
  for (int d = 0; d < D; ++d) out.g[d].own[i] += lane_sum<W>(mine_g[d]);
  out.div.own[i] += lane_sum<W>(mine_div);
  for (int e = 0; e < D * D; ++e) out.gv[e].own[i] += lane_sum<W>(mine_gv[e]);
}

}  // namespace gridsph::cpu
