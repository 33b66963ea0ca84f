#pragma once
// The SPH sums for one particle i, written once for every precision policy P and dimension D.
// density_of and force_of are the GPU's loops (one thread per particle) and the reference the
// CPU's symmetric passes are tested against: each is a pure gather that reads its neighbours and
// writes only particle i, in a fixed order (cell order, then sorted order within a cell). The
// per-pair pieces (kernel.w, fluid_pair, wall_pair, finish_force) are what every loop shares.
#include "constants.hpp"
#include "neighbour_rows.hpp"
#include "particle_view.hpp"

namespace gridsph {

// Summation density, eq. (6), with kernel K: rho_i = m sum_j W_ij over fluid and boundary
// particles (self included). All particles carry the same mass, so h_ij = h and m_j = m.
template <class P, int D, class K>
GRIDSPH_HD typename P::Real density_of_with(int i, const FluidView<P, D>& f, CellTable fc, const BoundaryView<P, D>& b,
                                            CellTable bc, const GridFrame<D>& g, const K& kern,
                                            typename P::Real mass) {
  using Real = typename P::Real;
  const auto pi = P::template load<D>(f.x, f.cell, i);
  const Vec<D, int32_t> ci = g.unlinear(f.lin[i]);
  Real sum = Real(0);
  const RowRanges<D> fr = candidate_rows<D>(g, ci, fc.start);
  for (int r = 0; r < fr.count; ++r)
    for (int j = fr.begin[r]; j < fr.end[r]; ++j) {
      const auto rij = P::pair_vector(pi, P::template load<D>(f.x, f.cell, j), g);
      const Real r2 = dot(rij, rij);
      if (r2 < kern.support2) sum += kern.w(r2);
    }
  if (b.n > 0) {
    const RowRanges<D> br = candidate_rows<D>(g, ci, bc.start);
    for (int r = 0; r < br.count; ++r)
      for (int j = br.begin[r]; j < br.end[r]; ++j) {
        const auto rij = P::pair_vector(pi, P::template load<D>(b.x, b.cell, j), g);
        const Real r2 = dot(rij, rij);
        if (r2 < kern.support2) sum += kern.w(r2);
      }
  }
  return mass * sum;
}

// The paper's: with the run's cubic spline.
template <class P, int D>
GRIDSPH_HD typename P::Real density_of(int i, const FluidView<P, D>& f, CellTable fc,
                                       const BoundaryView<P, D>& b, CellTable bc,
                                       const GridFrame<D>& g,
                                       const Constants<typename P::Real, D>& k) {
  return density_of_with<P, D>(i, f, fc, b, bc, g, k.kernel, k.mass);
}

// What the pair sums need of a particle besides its position and velocity: p / rho^2 and the
// sound speed, functions of its density only. The GPU evaluates them per pair; the CPU once per
// particle after the density pass (the same expressions, so the same bits).
template <class Real>
GRIDSPH_HD Real pressure_term(Real rho, Real p) {
  return p / (rho * rho);
}

template <class Real, int D>
struct ForceResult {
  Vec<D, Real> a;  // acceleration
  Real dt;         // this particle's stable time-step bound (before the Courant factor)
};

// What the force sums need of particle i itself.
template <class P, int D>
struct ForceSubject {
  using Real = typename P::Real;
  typename P::template Pos<D> pos;
  Vec<D, typename P::Vel> v;
  Vec<D, int32_t> cell;
  Real rho, pr, c;  // density, p / rho^2, sound speed

  GRIDSPH_HD static ForceSubject load(int i, const FluidView<P, D>& f, const GridFrame<D>& g,
                                      const Constants<Real, D>& k) {
    ForceSubject s;
    s.pos = P::template load<D>(f.x, f.cell, i);
    s.cell = g.unlinear(f.lin[i]);
    for (int d = 0; d < D; ++d) s.v[d] = f.v[d][i];
    s.rho = f.rho[i];
    s.pr = pressure_term(s.rho, f.p[i]);
    s.c = k.eos.sound_speed(s.rho);
    return s;
  }
};

// One fluid neighbour j of eq. (7) with (8)-(13): the acceleration contribution is s * r_ij, and
// |mu_ij| enters the viscous time-step bound. Zero outside the support (grad_factor is 0 there);
// finite with r_ij = 0 for j = i. pr = p / rho^2, c = sound speed.
template <class Real, int D>
GRIDSPH_HD void fluid_pair(const Constants<Real, D>& k, Real rho_i, Real pr_i, Real c_i, Real r2,
                           Real vr, Real rho_j, Real pr_j, Real c_j, Real& s, Real& abs_mu) {
  const Real mu = k.visc.mu(vr, r2);
  const Real cbar = Real(0.5) * (c_i + c_j);
  const Real rhobar = Real(0.5) * (rho_i + rho_j);
  const Real pi_ij = k.visc.pi(vr, mu, cbar, rhobar);
  const Real fw = k.kernel.grad_factor(r2);
  s = -k.mass * (pr_i + pr_j + pi_ij) * fw;
  abs_mu = r2 < k.kernel.support2 ? (mu < Real(0) ? -mu : mu) : Real(0);
}

// One boundary neighbour: it mirrors particle i (p_j = p_i, rho_j = rho_i, c_j = c_i), is at
// rest (vr = v_i . r_ij), and repels within r0.
template <class Real, int D>
GRIDSPH_HD void wall_pair(const Constants<Real, D>& k, Real rho_i, Real pr_i, Real c_i, Real r2, Real vr,
                          Real& s, Real& abs_mu) {
  const Real mu = k.visc.mu(vr, r2);
  const Real pi_ij = k.wall_visc * k.visc.pi(vr, mu, c_i, rho_i);
  const Real fw = k.kernel.grad_factor(r2);
  s = -k.mass * (pr_i + pr_i + pi_ij) * fw + k.wall.factor(r2);
  abs_mu = r2 < k.kernel.support2 ? (mu < Real(0) ? -mu : mu) : Real(0);
}

// Gravity, and the time-step bound of Monaghan (1992):
//   dt_i = min( sqrt(h/|a_i|), h / (c_i + 0.6 (alpha c_i + beta max_j |mu_ij|)) ).
template <class Real, int D>
GRIDSPH_HD ForceResult<Real, D> finish_force(const Constants<Real, D>& k, Vec<D, Real> acc, Real c_i,
                                             Real max_mu) {
  for (int d = 0; d < D; ++d) acc[d] += k.gravity[d];
  ForceResult<Real, D> out;
  out.a = acc;
  const Real amag = gsqrt(dot(acc, acc));
  const Real dt_f = amag > Real(0) ? gsqrt(k.h / amag) : Real(1e30);
  const Real dt_v = k.h / (c_i + Real(0.6) * (k.visc.alpha * c_i + k.visc.beta * max_mu));
  out.dt = gmin(dt_f, dt_v);
  return out;
}

// Momentum equation (7) with artificial viscosity (8)-(13), boundary repulsion and gravity:
//   dv_i/dt = - sum_j m (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W(r_ij) + f_wall + g
// Fluid neighbours contribute as in (7). A boundary neighbour j mirrors particle i and is at
// rest, so the wall supplies the pressure support that the missing fluid would have supplied;
// the Lennard-Jones repulsion (boundary_force.hpp) stops any particle that still comes closer
// than r0. Walls are free-slip by default: the artificial viscosity acts against wall particles
// only with physics.wall_viscosity (it then slows the drainage along the walls noticeably at
// coarse resolution, see docs/physics.md).
// The per-pair physics lives in fluid_pair / wall_pair so that any other loop driver uses exactly
// the same formulas: the CPU runs them once per pair in SIMD chunks of rows
// (src/cpu/half_stencil.hpp), the GPU runs this loop, one candidate at a time behind a branch on
// r < 2h.
template <class P, int D>
GRIDSPH_HD ForceResult<typename P::Real, D> force_of(int i, const FluidView<P, D>& f, CellTable fc,
                                                      const BoundaryView<P, D>& b, CellTable bc,
                                                      const GridFrame<D>& g,
                                                      const Constants<typename P::Real, D>& k) {
  using Real = typename P::Real;
  const auto me = ForceSubject<P, D>::load(i, f, g, k);
  Vec<D, Real> acc = zero_vec<D, Real>();
  Real max_mu = Real(0);

  const RowRanges<D> fr = candidate_rows<D>(g, me.cell, fc.start);
  for (int r = 0; r < fr.count; ++r)
    for (int j = fr.begin[r]; j < fr.end[r]; ++j) {
      const auto rij = P::pair_vector(me.pos, P::template load<D>(f.x, f.cell, j), g);
      const Real r2 = dot(rij, rij);
      if (!(r2 < k.kernel.support2)) continue;  // most candidates of the 3^D cells are outside 2h
      Real vr = Real(0);
      for (int d = 0; d < D; ++d) vr += Real(me.v[d] - f.v[d][j]) * rij[d];
      Real s, amu;
      const Real rho_j = f.rho[j];
      fluid_pair<Real, D>(k, me.rho, me.pr, me.c, r2, vr, rho_j, pressure_term(rho_j, f.p[j]),
                          k.eos.sound_speed(rho_j), s, amu);
      for (int d = 0; d < D; ++d) acc[d] += s * rij[d];
      max_mu = gmax(max_mu, amu);
    }
  if (b.n > 0) {
    const RowRanges<D> br = candidate_rows<D>(g, me.cell, bc.start);
    for (int r = 0; r < br.count; ++r)
      for (int j = br.begin[r]; j < br.end[r]; ++j) {
        const auto rij = P::pair_vector(me.pos, P::template load<D>(b.x, b.cell, j), g);
        const Real r2 = dot(rij, rij);
        if (!(r2 < k.kernel.support2)) continue;
        Real vr = Real(0);
        for (int d = 0; d < D; ++d) vr += Real(me.v[d]) * rij[d];
        Real s, amu;
        wall_pair<Real, D>(k, me.rho, me.pr, me.c, r2, vr, s, amu);
        for (int d = 0; d < D; ++d) acc[d] += s * rij[d];
        max_mu = gmax(max_mu, amu);
      }
  }
  return finish_force<Real, D>(k, acc, me.c, max_mu);
}

}  // namespace gridsph
