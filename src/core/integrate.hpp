#pragma once
// Leapfrog (kick-drift-kick) updates of one particle, in the order of the paper's Fig. 1:
//   (1/2)  v^n       = v^(n-1/2) + dt_(n-1)/2 * a^(n-1)     after density and EOS of step n
//          a^n       = momentum + external forces at (x^n, v^n)
//   (2/2)  v^(n+1/2) = v^n + dt_n/2 * a^n
//          x^(n+1)   = x^n + dt_n * v^(n+1/2)
// The kick runs in the policy's velocity type (double in the grid mode), the drift in the
// policy's own position arithmetic (advance).
#include "particle_view.hpp"
#include "precision.hpp"

namespace gridsph {

template <class P, int D>
GRIDSPH_HD void kick(int i, const FluidView<P, D>& f, double half_dt) {
  using Vel = typename P::Vel;
  const Vel hd = Vel(half_dt);
  for (int d = 0; d < D; ++d) f.v[d][i] = f.v[d][i] + hd * Vel(f.a[d][i]);
}

template <class P, int D>
GRIDSPH_HD void kick_drift(int i, const FluidView<P, D>& f, double dt, const GridFrame<D>& g) {
  using Vel = typename P::Vel;
  kick<P, D>(i, f, 0.5 * dt);
  Vec<D, Vel> v;
  for (int d = 0; d < D; ++d) v[d] = f.v[d][i];
  auto pos = P::template load<D>(f.x, f.cell, i);
  P::advance(pos, v, dt, g);
  P::template store<D>(f.x, f.cell, i, pos);
}

}  // namespace gridsph
