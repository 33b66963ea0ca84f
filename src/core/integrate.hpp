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

namespace gridsph {

// The symplectic scheme of DualSPHysics (position Verlet as a predictor-corrector, two force
// evaluations per step), per particle. v_n and rho_n hold the step's start values.
//   predictor:  v^(n+1/2) = v^n + dt/2 a^n,  rho^(n+1/2) = rho^n + dt/2 drho^n,  x^(n+1/2) = x^n + dt/2 v^n
//   corrector:  v^(n+1) = v^n + dt a^(n+1/2),  x^(n+1) = x^(n+1/2) + dt/2 v^(n+1),
//               rho^(n+1) = rho^n (2 - eps) / (2 + eps),  eps = -(drho^(n+1/2) / rho^(n+1/2)) dt
// (continuity density only; a summation density follows the positions).
template <class P, int D>
GRIDSPH_HD void symplectic_predict(int i, const FluidView<P, D>& f, typename P::Vel* const* v_n,
                                   typename P::Real* rho_n, const typename P::Real* drho, double dt,
                                   const GridFrame<D>& g) {
  using Vel = typename P::Vel;
  using Real = typename P::Real;
  Vec<D, Vel> v0;
  for (int d = 0; d < D; ++d) {
    v0[d] = v_n[d][i] = f.v[d][i];
    f.v[d][i] = v0[d] + Vel(0.5 * dt) * Vel(f.a[d][i]);
  }
  if (drho) {
    rho_n[i] = f.rho[i];
    f.rho[i] = f.rho[i] + Real(0.5 * dt) * drho[i];
  }
  auto pos = P::template load<D>(f.x, f.cell, i);
  P::advance(pos, v0, 0.5 * dt, g);
  P::template store<D>(f.x, f.cell, i, pos);
}

template <class P, int D>
GRIDSPH_HD void symplectic_correct(int i, const FluidView<P, D>& f, typename P::Vel* const* v_n,
                                   const typename P::Real* rho_n, const typename P::Real* drho, double dt,
                                   const GridFrame<D>& g) {
  using Vel = typename P::Vel;
  using Real = typename P::Real;
  Vec<D, Vel> v1;
  for (int d = 0; d < D; ++d) f.v[d][i] = v1[d] = v_n[d][i] + Vel(dt) * Vel(f.a[d][i]);
  if (drho) {
    const Real eps = -(drho[i] / f.rho[i]) * Real(dt);
    f.rho[i] = rho_n[i] * (Real(2) - eps) / (Real(2) + eps);
  }
  auto pos = P::template load<D>(f.x, f.cell, i);
  P::advance(pos, v1, 0.5 * dt, g);
  P::template store<D>(f.x, f.cell, i, pos);
}

}  // namespace gridsph

namespace gridsph {

// DualSPHysics' Verlet scheme, per particle (one force evaluation per step): with the previous
// step's velocity and density in v_old and rho_old,
//   x^(n+1)   = x^n + dt v^n + dt^2/2 a^n
//   v^(n+1)   = v^(n-1) + 2 dt a^n,       rho^(n+1) = rho^(n-1) + 2 dt drho^n
// and, on an Euler step (every verlet_every steps, and the first), v^(n+1) = v^n + dt a^n,
// rho^(n+1) = rho^n + dt drho^n, which brings the two interleaved sequences back together.
// Afterwards v_old, rho_old hold step n's values.
template <class P, int D>
GRIDSPH_HD void verlet_step(int i, const FluidView<P, D>& f, typename P::Vel* const* v_old, typename P::Real* rho_old,
                            const typename P::Real* drho, double dt, bool euler, const GridFrame<D>& g) {
  using Vel = typename P::Vel;
  using Real = typename P::Real;
  Vec<D, Vel> drift;
  for (int d = 0; d < D; ++d) {
    const Vel v = f.v[d][i], a = Vel(f.a[d][i]);
    drift[d] = v + Vel(0.5 * dt) * a;  // x += dt (v + dt/2 a)
    f.v[d][i] = euler ? v + Vel(dt) * a : v_old[d][i] + Vel(2 * dt) * a;
    v_old[d][i] = v;
  }
  if (drho) {
    const Real rho = f.rho[i];
    f.rho[i] = euler ? rho + Real(dt) * drho[i] : rho_old[i] + Real(2 * dt) * drho[i];
    rho_old[i] = rho;
  }
  auto pos = P::template load<D>(f.x, f.cell, i);
  P::advance(pos, drift, dt, g);
  P::template store<D>(f.x, f.cell, i, pos);
}

}  // namespace gridsph
