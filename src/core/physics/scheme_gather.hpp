#pragma once
// The configurable scheme's sums for one particle i as pure gathers, written once for every
// policy, dimension and kernel: the CUDA backend's loops (one thread per particle) and the
// reference the CPU's symmetric sweep (cpu/scheme_half.hpp) is tested against. Each reads its
// neighbours and writes only particle i, in a fixed order (cell order, then sorted order within a
// cell); the per-pair terms are scheme_terms.hpp's, as on the CPU. What a neighbour j needs
// (p / rho^2, its sound speed, 1 / rho) is computed per pair from its density and pressure,
// with the same expressions as the CPU's per-particle arrays, so the same bits.
#include "core/interaction.hpp"
#include "core/neighbour_rows.hpp"
#include "core/particle_view.hpp"
#include "core/physics/density_gradient.hpp"
#include "core/physics/scheme_terms.hpp"

namespace gridsph {

template <class Real, int D>
struct SchemeForce {
  Vec<D, Real> a;  // acceleration with gravity
  Real drho;       // drho/dt (continuity and diffusion)
  Real dt;         // the particle's time-step bound (before the Courant factor)
};

// One wall neighbour j of fluid particle i (velocity v_i, rho_i, pr_i = p_i / rho_i^2, c_i) at
// r_ij, r2: the pair's terms (its acceleration on i is s r_ij + lam v_ij), and v_ij. What
// scheme_force_of adds per wall neighbour, and what the wall-force measure turns round
// (core/wall_force_sums.hpp).
// pr_j, c_j: the wall particle's p / rho^2 and sound speed (used by dynamic walls only), as
// scheme_wall_neighbour computes them; the CPU's sweep takes them from arrays filled once per
// step, so that no powf (the sound speed) is left in its lanes.
template <class P, int D, class K, class VelVec>
GRIDSPH_HD_INLINE SchemePair<typename P::Real> scheme_wall_neighbour_with(
    const SchemeTerms<typename P::Real, D>& k, const K& kern, const BoundaryView<P, D>& b, int j, const VelVec& v_i,
    const Vec<D, typename P::Real>& rij, typename P::Real r2, typename P::Real rho_i, typename P::Real pr_i,
    typename P::Real c_i, typename P::Real (&vij)[D], typename P::Real pr_j, typename P::Real c_j) {
  using Real = typename P::Real;
  Real vr = Real(0), gr = Real(0);
  for (int d = 0; d < D; ++d) {
    vij[d] = Real(v_i[d] - b.v[d][j]);  // a repulsive or dbc wall's v is 0
    vr += vij[d] * rij[d];
    gr += k.gravity[d] * rij[d];
  }
  const Real F = kern.grad_factor(r2);
  return k.wall_state != Real(0) ? scheme_dbc_pair<Real, D>(k, F, r2, vr, rho_i, pr_i, c_i, b.rho[j], pr_j, c_j)
                                 : scheme_wall_pair<Real, D>(k, F, r2, vr, gr, rho_i, pr_i, c_i);
}

template <class P, int D, class K, class VelVec>
GRIDSPH_HD_INLINE SchemePair<typename P::Real> scheme_wall_neighbour(
    const SchemeTerms<typename P::Real, D>& k, const K& kern, const BoundaryView<P, D>& b, int j, const VelVec& v_i,
    const Vec<D, typename P::Real>& rij, typename P::Real r2, typename P::Real rho_i, typename P::Real pr_i,
    typename P::Real c_i, typename P::Real (&vij)[D]) {
  using Real = typename P::Real;
  if (k.wall_state == Real(0)) return scheme_wall_neighbour_with<P, D>(k, kern, b, j, v_i, rij, r2, rho_i, pr_i, c_i, vij, Real(0), Real(0));
  const Real rho_j = b.rho[j];
  return scheme_wall_neighbour_with<P, D>(k, kern, b, j, v_i, rij, r2, rho_i, pr_i, c_i, vij,
                                          pressure_term(rho_j, b.p[j]), k.eos.sound_speed(rho_j));
}

// Momentum, viscosity, continuity and diffusion of particle i over every neighbour, then gravity
// and the bound (scheme_finish). G: the renormalised density gradients (Antuono's diffusion).
template <class P, int D, class K>
GRIDSPH_HD SchemeForce<typename P::Real, D> scheme_force_of(int i, const FluidView<P, D>& f, CellTable fc,
                                                            const BoundaryView<P, D>& b, CellTable bc,
                                                            const GridFrame<D>& g, const K& kern,
                                                            const SchemeTerms<typename P::Real, D>& k,
                                                            const GradientArrays<typename P::Real, D>& G) {
  using Real = typename P::Real;
  const auto pos_i = P::template load<D>(f.x, f.cell, i);
  const Vec<D, int32_t> ci = g.unlinear(f.lin[i]);
  Vec<D, typename P::Vel> v_i;
  for (int d = 0; d < D; ++d) v_i[d] = f.v[d][i];
  const Real rho_i = f.rho[i], pr_i = pressure_term(rho_i, f.p[i]), c_i = k.eos.sound_speed(rho_i);
  const Real inv_rho_i = Real(1) / rho_i;
  const bool antuono = G.d[0] != nullptr;
  Real G_i[D] = {};
  if (antuono)
    for (int d = 0; d < D; ++d) G_i[d] = G.d[d][i];
  Vec<D, Real> acc = zero_vec<D, Real>();
  Real drho = Real(0), max_mu = Real(0);
  for_each_near<P, D>(f, fc.start, g, ci, pos_i, Real(kern.support2), i, [&](int j, const auto& rij, Real r2) {
    Real vij[D];
    Real vr = Real(0), x = Real(0);
    for (int d = 0; d < D; ++d) {
      vij[d] = Real(v_i[d] - f.v[d][j]);
      vr += vij[d] * rij[d];
      x += k.hyd[d] * rij[d];
    }
    Real gdot = Real(0);
    if (antuono) {
      for (int d = 0; d < D; ++d) gdot += (G_i[d] + G.d[d][j]) * rij[d];
      gdot *= Real(0.5);
    }
    const Real rho_j = f.rho[j];
    const Real F = kern.grad_factor(r2);
    const auto t = scheme_fluid_pair<Real, D>(k, F, r2, vr, x, gdot, rho_i, inv_rho_i, pr_i, c_i, rho_j,
                                              Real(1) / rho_j, pressure_term(rho_j, f.p[j]),
                                              k.eos.sound_speed(rho_j));
    for (int d = 0; d < D; ++d) acc[d] += t.s * rij[d] + t.lam * vij[d];
    drho += t.drho + t.diff_i;
    max_mu = gmax(max_mu, t.abs_mu);
  });
  if (b.n > 0)
    for_each_near<P, D>(b, bc.start, g, ci, pos_i, k.wall_reach2(Real(kern.support2)), -1,
                        [&](int j, const auto& rij, Real r2) {
      Real vij[D];
      const auto t = scheme_wall_neighbour<P, D>(k, kern, b, j, v_i, rij, r2, rho_i, pr_i, c_i, vij);
      for (int d = 0; d < D; ++d) acc[d] += t.s * rij[d] + t.lam * vij[d];
      drho += t.drho;
      max_mu = gmax(max_mu, t.abs_mu);
    });
  SchemeForce<Real, D> out;
  out.dt = scheme_finish<Real, D>(k, acc, c_i, max_mu);
  out.a = acc;
  out.drho = drho;
  return out;
}

}  // namespace gridsph
