#pragma once
// Dynamic boundary particles (scheme.walls = "dbc"; Crespo et al. 2007, as DualSPHysics runs
// them), written once for every policy, dimension, kernel and backend. A wall particle b is at
// rest and has a density of its own, from the continuity equation over its fluid neighbours j,
//
//   drho_b/dt = sum_j m (v_b - v_j) . grad_b W_bj = -sum_j m F (v_j . r_bj),
//
// advanced with the fluid and never below rho0 (a wall that sucked fluid in would leak), and the
// pressure of the EOS. A fluid particle then sees the wall's pressure in its momentum equation
// (scheme_terms.hpp, scheme_dbc_pair), with no repulsive force.
//
// The walls' first density is the hydrostatic one of the fluid around them (the fluid starts
// hydrostatic): a Shepard interpolation of p_j + rho_j g . r_bj, inverted by the EOS. Walls that
// start at rho0 under a water column let it sink into them until the continuity equation has
// compressed them, a transient that rings through the tank.
//
// Each function gathers the fluid neighbours of one wall particle in cell order, then sorted
// order within a cell (for_each_near), and writes only that particle: the same sums on the CPU
// (a parallel loop over the walls) and on the GPU (one thread per wall particle).
#include "core/neighbour_rows.hpp"
#include "core/particle_view.hpp"
#include "core/physics/scheme_terms.hpp"

namespace gridsph {

// drho_b/dt of wall particle b.
template <class P, int D, class K>
GRIDSPH_HD typename P::Real wall_continuity_of(int b, const BoundaryView<P, D>& w, const FluidView<P, D>& f,
                                               CellTable fc, const GridFrame<D>& g, const K& kern,
                                               const SchemeTerms<typename P::Real, D>& k) {
  using Real = typename P::Real;
  const auto pos_b = P::template load<D>(w.x, w.cell, b);
  Real sum = Real(0);
  for_each_near<P, D>(f, fc.start, g, g.unlinear(w.lin[b]), pos_b, Real(kern.support2), -1,
                      [&](int j, const auto& rbj, Real r2) {
    Real vr = Real(0);
    for (int d = 0; d < D; ++d) vr += Real(f.v[d][j]) * rbj[d];
    sum += kern.grad_factor(r2) * vr;
  });
  return -k.mass * sum;
}

// The first density of wall particle b: the EOS's density of the Shepard-interpolated
// hydrostatic pressure of its fluid neighbours, at least rho0 (rho0 with none).
template <class P, int D, class K>
GRIDSPH_HD typename P::Real wall_initial_density_of(int b, const BoundaryView<P, D>& w, const FluidView<P, D>& f,
                                                    CellTable fc, const GridFrame<D>& g, const K& kern,
                                                    const SchemeTerms<typename P::Real, D>& k) {
  using Real = typename P::Real;
  const auto pos_b = P::template load<D>(w.x, w.cell, b);
  Real wsum = Real(0), psum = Real(0);
  for_each_near<P, D>(f, fc.start, g, g.unlinear(w.lin[b]), pos_b, Real(kern.support2), -1,
                      [&](int j, const auto& rbj, Real r2) {
    Real gr = Real(0);
    for (int d = 0; d < D; ++d) gr += k.gravity[d] * rbj[d];
    const Real wj = kern.w(r2);
    wsum += wj;
    psum += wj * (f.p[j] + f.rho[j] * gr);
  });
  if (!(wsum > Real(0))) return k.eos.rho0;
  const Real p = psum / wsum;
  return p > Real(0) ? gmax(k.eos.density(p), k.eos.rho0) : k.eos.rho0;
}

// A wall's density advanced by dt at rate drho from rho_start, never below rho0 (DualSPHysics
// clamps its boundary density the same way, so that a wall never draws fluid in).
template <class Real>
GRIDSPH_HD_INLINE Real advance_wall_density(Real rho_start, Real drho, Real dt, Real rho0) {
  return gmax(rho_start + dt * drho, rho0);
}

}  // namespace gridsph
