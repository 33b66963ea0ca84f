#pragma once
// The CPU's vectorised drivers of the SPH sums: the same per-pair physics as the GPU's
// interaction.hpp (kernel.w, fluid_pair, wall_pair, finish_force), evaluated for every candidate
// of a row in SIMD lanes instead of one candidate at a time behind a branch.
//
// A row of candidate cells is a contiguous particle range [b, e) of about 24 particles in 2D, too
// short for a plain SIMD loop (its remainder runs scalar). So the range is walked in chunks of
// exactly W lanes, the lanes past e masked (they read particles of other cells: valid memory);
// only where a chunk would run past the end of the arrays does the rest go one by one. Each lane
// keeps its own partial sums, added up in lane order at the end.
//
// The order of every addition is fixed by the code, never by the thread count, so results stay
// bit-identical for any number of threads.
#include "core/constants.hpp"
#include "core/interaction.hpp"
#include "core/neighbour_rows.hpp"
#include "core/particle_view.hpp"
#include "core/precision.hpp"

namespace gridsph::cpu {


// Calls pair(lane, j, valid) for j in [b, e) in chunks of W lanes; `valid` is false for the
// padding lanes of the last chunk. n is the length of the arrays behind j.
template <int W, class Pair>
inline void for_row_chunks(int b, int e, int n, Pair&& pair) {
  int jb = b;
  for (; jb < e && jb + W <= n; jb += W) {
#pragma omp simd
    for (int l = 0; l < W; ++l) pair(l, jb + l, jb + l < e);
  }
  for (int j = jb; j < e; ++j) pair(j - jb, j, true);  // e - jb < W here
}

template <int W, class Real>
inline Real lane_sum(const Real (&v)[W]) {
  Real s = v[0];
  for (int l = 1; l < W; ++l) s += v[l];
  return s;
}

template <int W, class Real>
inline Real lane_max(const Real (&v)[W]) {
  Real s = v[0];
  for (int l = 1; l < W; ++l) s = gmax(s, v[l]);
  return s;
}

// Summation density, eq. (6), as density_of in interaction.hpp.
template <class P, int D>
inline typename P::Real density_rows(int i, const FluidView<P, D>& f, CellTable fc,
                                     const BoundaryView<P, D>& b, CellTable bc,
                                     const GridFrame<D>& g,
                                     const Constants<typename P::Real, D>& k) {
  using Real = typename P::Real;
  constexpr int W = P::cpu_lanes;
  const auto pi = P::template load<D>(f.x, f.cell, i);
  const Vec<D, int32_t> ci = g.unlinear(f.lin[i]);
  const auto kern = k.kernel;
  const Real far = Real(4) * kern.support2;  // a padding lane's r^2: W(far) = 0
  Real sum[W] = {};
  auto rows = [&](const RowRanges<D>& rr, auto x, auto cell, int n) {
    for (int r = 0; r < rr.count; ++r) {
      const int e = rr.end[r];
      for_row_chunks<W>(rr.begin[r], e, n, [&](int l, int j, bool valid) {
        const auto rij = P::pair_vector(pi, P::template load<D>(x, cell, j), g);
        const Real r2 = valid ? dot(rij, rij) : far;
        sum[l] += kern.w(r2);
      });
    }
  };
  rows(candidate_rows<D>(g, ci, fc.start), f.x, f.cell, f.n);
  if (b.n > 0) rows(candidate_rows<D>(g, ci, bc.start), b.x, b.cell, b.n);
  return k.mass * lane_sum<W>(sum);
}


// Momentum equation (7) with (8)-(13), boundary repulsion and gravity, as force_of in
// interaction.hpp: the same ForceSubject, fluid_pair, wall_pair and finish_force. pr and c hold
// every fluid particle's p / rho^2 and sound speed (pressure_term, eos.sound_speed), evaluated
// once per particle instead of once per pair; that also keeps a general gamma's pow out of the
// vector loop.
template <class P, int D>
inline ForceResult<typename P::Real, D> force_rows(int i, const FluidView<P, D>& f,
                                                   const typename P::Real* pr,
                                                   const typename P::Real* c, CellTable fc,
                                                   const BoundaryView<P, D>& b, CellTable bc,
                                                   const GridFrame<D>& g,
                                                   const Constants<typename P::Real, D>& kref) {
  using Real = typename P::Real;
  constexpr int W = P::cpu_lanes;
  const Constants<Real, D> k = kref;  // a local copy: its fields are loop invariants to the vectoriser
  const auto me = ForceSubject<P, D>::load(i, f, g, k);
  const Real far = Real(4) * k.kernel.support2;  // padding lanes: grad_factor = 0, no repulsion
  Real acc[D][W] = {};
  Real mu[W] = {};

  const RowRanges<D> fr = candidate_rows<D>(g, me.cell, fc.start);
  for (int r = 0; r < fr.count; ++r)
    for_row_chunks<W>(fr.begin[r], fr.end[r], f.n, [&](int l, int j, bool valid) {
      const auto rij = P::pair_vector(me.pos, P::template load<D>(f.x, f.cell, j), g);
      const Real r2 = valid ? dot(rij, rij) : far;
      Real vr = Real(0);
      for (int d = 0; d < D; ++d) vr += Real(me.v[d] - f.v[d][j]) * rij[d];
      Real s, amu;
      fluid_pair<Real, D>(k, me.rho, me.pr, me.c, r2, vr, f.rho[j], pr[j], c[j], s, amu);
      for (int d = 0; d < D; ++d) acc[d][l] += s * rij[d];
      mu[l] = gmax(mu[l], amu);
    });
  if (b.n > 0) {
    const RowRanges<D> br = candidate_rows<D>(g, me.cell, bc.start);
    for (int r = 0; r < br.count; ++r)
      for_row_chunks<W>(br.begin[r], br.end[r], b.n, [&](int l, int j, bool valid) {
        const auto rij = P::pair_vector(me.pos, P::template load<D>(b.x, b.cell, j), g);
        const Real r2 = valid ? dot(rij, rij) : far;
        Real vr = Real(0);
        for (int d = 0; d < D; ++d) vr += Real(me.v[d]) * rij[d];
        Real s, amu;
        wall_pair<Real, D>(k, me.rho, me.pr, me.c, r2, vr, s, amu);
        for (int d = 0; d < D; ++d) acc[d][l] += s * rij[d];
        mu[l] = gmax(mu[l], amu);
      });
  }
  Vec<D, Real> a;
  for (int d = 0; d < D; ++d) a[d] = lane_sum<W>(acc[d]);
  return finish_force<Real, D>(k, a, me.c, lane_max<W>(mu));
}

}  // namespace gridsph::cpu
