#pragma once
// The configurable scheme's pair pass on the CPU (core/physics/scheme_terms.hpp): momentum,
// viscosity, continuity and density diffusion of every pair in one symmetric sweep, through the
// same half-stencil driver and SIMD row chunks as the paper's passes (half_stencil.hpp: every
// fluid-fluid pair once, its share added to both particles into the own / from-previous-layer
// accumulators, so the sums are bit-identical for any thread count). K is the kernel type: a
// template argument, so that the lanes' arithmetic is straight-line code.
#include <type_traits>

#include "core/physics/density_gradient.hpp"
#include "core/physics/scheme_gather.hpp"
#include "core/physics/scheme_terms.hpp"
#include "cpu/half_stencil.hpp"

namespace gridsph::cpu {

// The accumulators of one sweep (all zero on entry): acceleration, drho/dt and max |mu|.
template <class Real, int D>
struct SchemeSums {
  Split<Real> acc[D];
  Split<Real> drho;
  Split<Real> mu;
};

// What the sweep reads per fluid particle besides the view: p / rho^2, the sound speed and 1 / rho;
// per wall particle (b.n of each; zeros for repulsive walls): p / rho^2 and the sound speed.
// With the loads below from local pointers and no powf left in the wall loop, the chunk loops
// vectorise once everything is inlined (scheme_half below); they were all scalar before
// (docs/performance.md, "Grid against double per CPU").
template <class P, class K, int D>
static inline void scheme_half_body(int i, const CellRows<D>& rows, const FluidView<P, D>& f,
                        const typename P::Real* pr, const typename P::Real* c, const typename P::Real* inv_rho,
                        const SchemeSums<typename P::Real, D>& out,
                        const BoundaryView<P, D>& b, const GridFrame<D>& g, const K& kern_ref,
                        const SchemeTerms<typename P::Real, D>& kref,
                        const GradientArrays<typename P::Real, D>& G, const typename P::Real* wall_pr,
                        const typename P::Real* wall_c) {
  using Real = typename P::Real;
  constexpr int W = P::cpu_lanes;
  const SchemeTerms<Real, D> k = kref;  // local copies: loop invariants to the vectoriser
  const K kern = kern_ref;
  const auto pos_i = P::template load<D>(f.x, f.cell, i);
  const PositionArrays<P, D> fp(f), bp(b);  // locals: plain vector loads, not gathers (half_stencil.hpp)
  Vec<D, typename P::Vel> v_i;
  for (int d = 0; d < D; ++d) v_i[d] = f.v[d][i];
  const Real rho_i = f.rho[i], pr_i = pr[i], c_i = c[i], inv_rho_i = inv_rho[i];
  const bool antuono = G.d[0] != nullptr;
  const Real* Gd[D];  // locals, as the positions: read from G in the lanes, a masked pointer load
  for (int d = 0; d < D; ++d) Gd[d] = G.d[d];
  Real G_i[D] = {};
  if (antuono)
    for (int d = 0; d < D; ++d) G_i[d] = Gd[d][i];
  const Real far = Real(4) * kern.support2;
  Real mine[D][W] = {};
  Real mine_rho[W] = {};
  Real mine_mu[W] = {};
  const Real fluid_reach2 = kern.support2, wall_reach2 = k.wall_reach2(kern.support2);
  auto near = [&](const auto& x, const auto& cell, int j, Real reach2) GRIDSPH_LANE_INLINE {
    const auto rij = P::pair_vector(pos_i, P::template load<D>(x, cell, j), g);
    return dot(rij, rij) < reach2;
  };
  auto fluid = [&](int jb, int je, bool next_layer) {
    Real* acc_j[D];
    for (int d = 0; d < D; ++d) acc_j[d] = out.acc[d].target(next_layer);
    Real* const rho_j_out = out.drho.target(next_layer);
    Real* const mu_j_out = out.mu.target(next_layer);
    for_row_chunks_near<W>(jb, je, f.n, [&](int, int j) GRIDSPH_LANE_INLINE { return near(fp.x, fp.cell, j, fluid_reach2); },
                           [&](int l, int j, bool valid) GRIDSPH_LANE_INLINE {
      const auto rij = P::pair_vector(pos_i, P::template load<D>(fp.x, fp.cell, j), g);
      const Real r2 = valid ? dot(rij, rij) : far;
      Real vij[D];
      Real vr = Real(0), x = Real(0);
      for (int d = 0; d < D; ++d) {
        vij[d] = Real(v_i[d] - f.v[d][j]);
        vr += vij[d] * rij[d];
        x += k.hyd[d] * rij[d];
      }
      Real gdot = Real(0);
      if (antuono) {
        for (int d = 0; d < D; ++d) gdot += (G_i[d] + Gd[d][j]) * rij[d];
        gdot *= Real(0.5);
      }
      const Real F = kern.grad_factor(r2);
      const auto t = scheme_fluid_pair<Real, D>(k, F, r2, vr, x, gdot, rho_i, inv_rho_i, pr_i, c_i, f.rho[j],
                                                inv_rho[j], pr[j], c[j]);
      for (int d = 0; d < D; ++d) mine[d][l] += t.s * rij[d] + t.lam * vij[d];
      mine_rho[l] += t.drho + t.diff_i;
      mine_mu[l] = gmax(mine_mu[l], t.abs_mu);
      if (valid) {  // Newton's third law: r_ji = -r_ij, v_ji = -v_ij
        for (int d = 0; d < D; ++d) acc_j[d][j] -= t.s * rij[d] + t.lam * vij[d];
        rho_j_out[j] += t.drho + t.diff_j;
        mu_j_out[j] = gmax(mu_j_out[j], t.abs_mu);
      }
    });
  };
  fluid(i + 1, rows.own_end, false);
  for (int r = 0; r < rows.rest.count; ++r) fluid(rows.rest.begin[r], rows.rest.end[r], rows.rest.next_layer[r]);
  for (int r = 0; r < rows.wall.count; ++r)
    for_row_chunks_near<W>(rows.wall.begin[r], rows.wall.end[r], b.n,
                           [&](int, int j) GRIDSPH_LANE_INLINE { return near(bp.x, bp.cell, j, wall_reach2); },
                           [&](int l, int j, bool valid) GRIDSPH_LANE_INLINE {
      const auto rij = P::pair_vector(pos_i, P::template load<D>(bp.x, bp.cell, j), g);
      const Real r2 = valid ? dot(rij, rij) : far;
      Real vij[D];  // the gather's own wall term (core/physics/scheme_gather.hpp), so the same bits
      const auto t = scheme_wall_neighbour_with<P, D>(k, kern, b, j, v_i, rij, r2, rho_i, pr_i, c_i, vij,
                                                      wall_pr[j], wall_c[j]);
      for (int d = 0; d < D; ++d) mine[d][l] += t.s * rij[d] + t.lam * vij[d];
      mine_rho[l] += t.drho;
      mine_mu[l] = gmax(mine_mu[l], t.abs_mu);
    });
  for (int d = 0; d < D; ++d) out.acc[d].own[i] += lane_sum<W>(mine[d]);
  out.drho.own[i] += lane_sum<W>(mine_rho);
  out.mu.own[i] = gmax(out.mu.own[i], lane_max<W>(mine_mu));
}

// The sweep, flattened (every call inlined, as the paper's passes: half_stencil.hpp) where Real
// is float: single, grid and gridf. In double the flattened body's 8-lane chunks, two vectors a
// value, spilled: it ran 0.145 against 0.24 M particle-steps/s scalar (dsph3d, modern, 1 thread),
// so double keeps the plain call. static, as there: no out-of-line copy shared across files.
template <class P, class K, int D>
__attribute__((flatten)) static inline void scheme_half_flat(int i, const CellRows<D>& rows, const FluidView<P, D>& f,
                                                             const typename P::Real* pr, const typename P::Real* c,
                                                             const typename P::Real* inv_rho,
                                                             const SchemeSums<typename P::Real, D>& out,
                                                             const BoundaryView<P, D>& b, const GridFrame<D>& g,
                                                             const K& kern, const SchemeTerms<typename P::Real, D>& k,
                                                             const GradientArrays<typename P::Real, D>& G,
                                                             const typename P::Real* wall_pr,
                                                             const typename P::Real* wall_c) {
  scheme_half_body<P, K, D>(i, rows, f, pr, c, inv_rho, out, b, g, kern, k, G, wall_pr, wall_c);
}

template <class P, class K, int D>
static inline void scheme_half(int i, const CellRows<D>& rows, const FluidView<P, D>& f, const typename P::Real* pr,
                               const typename P::Real* c, const typename P::Real* inv_rho,
                               const SchemeSums<typename P::Real, D>& out, const BoundaryView<P, D>& b,
                               const GridFrame<D>& g, const K& kern, const SchemeTerms<typename P::Real, D>& k,
                               const GradientArrays<typename P::Real, D>& G, const typename P::Real* wall_pr,
                               const typename P::Real* wall_c) {
  if constexpr (std::is_same_v<typename P::Real, float>)
    scheme_half_flat<P, K, D>(i, rows, f, pr, c, inv_rho, out, b, g, kern, k, G, wall_pr, wall_c);
  else
    scheme_half_body<P, K, D>(i, rows, f, pr, c, inv_rho, out, b, g, kern, k, G, wall_pr, wall_c);
}

// The accumulators of the density-gradient sweep (all zero on entry): M's entries and g.
template <class Real, int D>
struct GradientSums {
  Split<Real> m[kSymmetricEntries<D>];
  Split<Real> g[D];
};

// Antuono's renormalised density gradient (core/physics/density_gradient.hpp): M_i and g_i of
// every fluid-fluid pair once, through the same driver as scheme_half; the walls are skipped.
template <class P, class K, int D>
inline void gradient_half(int i, const CellRows<D>& rows, const FluidView<P, D>& f, const typename P::Real* inv_rho,
                          const GradientSums<typename P::Real, D>& out, const GridFrame<D>& g, const K& kern_ref,
                          typename P::Real mass) {
  using Real = typename P::Real;
  constexpr int W = P::cpu_lanes;
  constexpr int NM = kSymmetricEntries<D>;
  const K kern = kern_ref;
  const auto pos_i = P::template load<D>(f.x, f.cell, i);
  const PositionArrays<P, D> fp(f);  // locals: plain vector loads, not gathers (half_stencil.hpp)
  const Real rho_i = f.rho[i], vol_i = mass * inv_rho[i];
  const Real far = Real(4) * kern.support2;
  Real mine_m[NM][W] = {};
  Real mine_g[D][W] = {};
  const Real reach2 = kern.support2;
  auto fluid = [&](int jb, int je, bool next_layer) {
    Real* m_j[NM];
    Real* g_j[D];
    for (int e = 0; e < NM; ++e) m_j[e] = out.m[e].target(next_layer);
    for (int d = 0; d < D; ++d) g_j[d] = out.g[d].target(next_layer);
    for_row_chunks_near<W>(jb, je, f.n, [&](int, int j) GRIDSPH_LANE_INLINE {
      const auto rij = P::pair_vector(pos_i, P::template load<D>(fp.x, fp.cell, j), g);
      return dot(rij, rij) < reach2;
    }, [&](int l, int j, bool valid) GRIDSPH_LANE_INLINE {
      const auto rij = P::pair_vector(pos_i, P::template load<D>(fp.x, fp.cell, j), g);
      const Real r2 = valid ? dot(rij, rij) : far;
      Vec<D, Real> rv;
      for (int d = 0; d < D; ++d) rv[d] = Real(rij[d]);
      Real pm[NM], pg[D];
      gradient_pair<Real, D>(kern.grad_factor(r2), rv, f.rho[j] - rho_i, pm, pg);
      const Real vol_j = mass * inv_rho[j];
      for (int e = 0; e < NM; ++e) mine_m[e][l] += vol_j * pm[e];
      for (int d = 0; d < D; ++d) mine_g[d][l] += vol_j * pg[d];
      if (valid) {  // j's share: the same outer product and vector (r_ji (x) r_ji = r_ij (x) r_ij;
                    // (rho_i - rho_j) F r_ji = (rho_j - rho_i) F r_ij), times V_i
        for (int e = 0; e < NM; ++e) m_j[e][j] += vol_i * pm[e];
        for (int d = 0; d < D; ++d) g_j[d][j] += vol_i * pg[d];
      }
    });
  };
  fluid(i + 1, rows.own_end, false);
  for (int r = 0; r < rows.rest.count; ++r) fluid(rows.rest.begin[r], rows.rest.end[r], rows.rest.next_layer[r]);
  for (int e = 0; e < NM; ++e) out.m[e].own[i] += lane_sum<W>(mine_m[e]);
  for (int d = 0; d < D; ++d) out.g[d].own[i] += lane_sum<W>(mine_g[d]);
}

}  // namespace gridsph::cpu
