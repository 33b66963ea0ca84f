#pragma once
// The per-pair terms of the configurable scheme ([scheme] in the case file, docs/physics.md),
// written once for every precision policy, dimension, kernel and backend. The paper's scheme
// keeps its own tuned terms (core/interaction.hpp); these add, for one pair of a fluid particle i
// and a neighbour j (r_ij = r_i - r_j, v_ij = v_i - v_j, grad_i W = F r_ij, F = (dW/dr)/r):
//
//   momentum (7)     dv_i/dt  += -m (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) F r_ij       (Pi: (8)-(13))
//   laminar          dv_i/dt  += 4 nu m F r^2 / ((rho_i + rho_j)(r^2 + eta^2)) v_ij   (Morris et al. 1997,
//                                                                                      as DualSPHysics writes it)
//   continuity       drho_i/dt += m F (v_ij . r_ij)
//   diffusion        drho_i/dt += 2 delta h c0 m F r^2 / (r^2 + eta^2) (rho_i - rho_j + H_ji) / rho_j
//       Molteni & Colagrossi (2009): H = 0. Fourtakas et al. (2019): H_ji = rho_j^H - rho_i^H, the
//       hydrostatic density difference, so that still water diffuses nothing; H_ji = rho0 ((1 + x)^(1/gamma)
//       - 1) with x = -rho0 g . r_ij / B, taken to second order in x (|x| <= gamma g 2h / c0^2,
//       5e-3 in the dam break: the third-order term is 1e-8 of rho0). Antuono et al. (2010):
//       H_ji = -(G_i + G_j) . r_ij / 2 with G the renormalised density gradients
//       (density_gradient.hpp), so that any linear density field diffuses nothing.
//   eta^2 = 0.01 h^2.
// Every term is symmetric or antisymmetric in i and j as written, so the CPU's half-stencil pass
// evaluates it once per pair (what j receives is given beside what i receives).
//
// A wall neighbour (the paper's fixed boundary particle) mirrors i and is at rest, with the
// hydrostatic pressure difference added: rho_j = rho_i, p_j = p_i + rho_i g . (r_j - r_i) (clamped
// at 0 where the EOS clamps). The paper's plain mirror p_j = p_i gives a particle next to a side
// wall only the fluid half of its kernel's pressure gradient, so in still water the wall column
// sinks and the tank circulates (0.18 m/s after 0.1 s in a 0.1 m tank with the modern scheme);
// with the hydrostatic term a wall neighbour supports i as the fluid it replaces would (as the
// wall pressure of Adami et al. 2012 does, from i alone). Its continuity term m F (v_i . r_ij)
// raises the density of a particle that approaches it (the pressure then pushes back, as
// DualSPHysics' DBC does); the repulsive force stays; no diffusion against walls (DualSPHysics
// switches DDT off there too: a wall's density is not a fluid's).
//
// A dynamic wall neighbour (scheme.walls = "dbc" or "mdbc", core/physics/dynamic_walls.hpp) has
// its own density rho_j, pressure p_j and velocity v_j (0 for dbc, mDBC's slip velocity): the
// momentum, viscosity and continuity terms are the fluid pair's, with no diffusion and no
// repulsion.
#include "core/boundary_force.hpp"
#include "core/eos.hpp"
#include "core/params.hpp"
#include "core/vec.hpp"
#include "core/viscosity.hpp"

namespace gridsph {

template <class T, int D>
struct SchemeTerms {
  T mass;
  T h;
  T courant;
  ArtificialViscosity<T> visc;  // alpha = beta = 0 with laminar viscosity
  T laminar;                    // 4 nu m (0: artificial viscosity)
  T eta2;                       // 0.01 h^2
  T ddt;                        // 2 delta h c0 m (0: no diffusion)
  Vec<D, T> hyd;                // -rho0 g / B with Fourtakas' diffusion, else 0: x = hyd . r_ij
  T antuono;                    // 1 with Antuono's diffusion (then gdot = (G_i + G_j) . r_ij / 2), else 0
  T hyd1, hyd2;                 // H(x) = hyd1 x + hyd2 x^2 (rho0/gamma, rho0 (1/gamma)(1/gamma - 1)/2)
  T wall_visc;                  // 1: viscosity also against wall particles
  T wall_state;                 // 1: dynamic walls (dbc, mdbc: their own density, pressure, velocity)
  WallRepulsion<T> wall;
  WallRepulsion<T> backstop;    // mdbc: the repulsion within 0.75 dx only (D = 0 otherwise)
  TaitEos<T> eos;
  Vec<D, T> gravity;
  T dt_nu;                      // laminar viscosity's bound 0.125 h^2 / nu (1e30 without)
  bool dualsphysics_dt;         // the time-step bound of DualSPHysics, else Monaghan's

  static SchemeTerms make(const PhysicsParams& p) {
    SchemeTerms s;
    const bool laminar = p.viscosity == ViscosityKind::laminar;
    s.mass = T(p.mass);
    s.h = T(p.h);
    s.courant = T(p.courant);
    s.visc = ArtificialViscosity<T>{laminar ? T(0) : T(p.alpha), laminar ? T(0) : T(p.beta), T(p.h),
                                    T(p.phi * p.phi)};
    s.laminar = laminar ? T(4 * p.nu * p.mass * p.laminar_lattice) : T(0);
    s.eta2 = T(0.01 * p.h * p.h);
    const bool diffusion = p.density == DensityKind::continuity && p.diffusion != DiffusionKind::none;
    s.ddt = diffusion ? T(2 * p.diffusion_delta * p.h * p.c0 * p.mass) : T(0);
    const bool fourtakas = diffusion && p.diffusion == DiffusionKind::fourtakas;
    for (int d = 0; d < D; ++d) s.hyd[d] = fourtakas ? T(-p.rho0 * p.gravity[d] / p.B) : T(0);
    s.antuono = diffusion && p.diffusion == DiffusionKind::antuono ? T(1) : T(0);
    const double ig = 1.0 / p.gamma;
    s.hyd1 = T(p.rho0 * ig);
    s.hyd2 = T(p.rho0 * ig * (ig - 1) * 0.5);
    // mDBC's no slip is a velocity for the viscous term: on against the walls
    const bool no_slip = p.walls == WallKind::mdbc && p.wall_slip == WallSlip::no_slip;
    s.wall_visc = p.wall_viscosity || no_slip ? T(1) : T(0);
    s.wall_state = p.walls != WallKind::repulsive ? T(1) : T(0);
    s.wall = WallRepulsion<T>{T(p.wall_D), T(p.wall_r0 * p.wall_r0)};
    const bool mdbc = p.walls == WallKind::mdbc;
    s.backstop = WallRepulsion<T>{mdbc ? T(p.wall_D) : T(0), T(0.5625 * p.dx * p.dx)};
    s.eos = TaitEos<T>{T(p.rho0), T(1.0 / p.rho0), T(p.B), T(p.c0), T(p.gamma), p.gamma == 7.0,
                       p.clamp_negative_pressure, T(p.p_background)};
    for (int d = 0; d < D; ++d) s.gravity[d] = T(p.gravity[d]);
    s.dt_nu = laminar ? T(0.125 * p.h * p.h / p.nu) : T(1e30);
    s.dualsphysics_dt = p.time_step == TimeStepKind::dualsphysics;
    return s;
  }

  GRIDSPH_HD_INLINE T hydrostatic(T x) const { return (hyd1 + hyd2 * x) * x; }
  // How far a wall particle acts: the kernel's support, and the repulsion's range r0 beside it.
  GRIDSPH_HD_INLINE T wall_reach2(T support2) const { return wall_state != T(0) ? support2 : gmax(support2, wall.r0sq); }
};

// What one pair gives: s (acceleration of i: s r_ij + lam v_ij; of j: the negatives), drho (to
// both), ddt_i and ddt_j (the diffusion to each) and |mu| for the time-step bound.
template <class T>
struct SchemePair {
  T s, lam, drho, diff_i, diff_j, abs_mu;
};

// One fluid-fluid pair. r2 = |r_ij|^2 (out of reach: every result 0, through F = 0), vr = v_ij . r_ij,
// x = hyd . r_ij, gdot = (G_i + G_j) . r_ij / 2 (Antuono's diffusion; else unused); rho, 1/rho,
// pr = p/rho^2, c of both. The terms that are off (zero coefficient) are skipped: the branch is
// the same for every pair of a run.
template <class T, int D>
GRIDSPH_HD_INLINE SchemePair<T> scheme_fluid_pair(const SchemeTerms<T, D>& k, T F, T r2, T vr, T x, T gdot, T rho_i,
                                                  T inv_rho_i, T pr_i, T c_i, T rho_j, T inv_rho_j, T pr_j, T c_j) {
  SchemePair<T> o;
  const T mu = k.visc.mu(vr, r2);
  const T pi_ij = k.visc.pi(vr, mu, T(0.5) * (c_i + c_j), T(0.5) * (rho_i + rho_j));
  o.s = -k.mass * (pr_i + pr_j + pi_ij) * F;
  // The switched terms are products with their coefficient (0 when off), not selects on it: GCC
  // 12 does not vectorise a select whose condition is a run-time constant, and with it the CPU's
  // whole sweep ran scalar. Off, a term is +-0 instead of +0, which leaves every sum it is added
  // to unchanged (x + -0 = x, and the accumulators start at +0), so the results are the same bits.
  const T fr = F * r2 / (r2 + k.eta2);
  o.lam = k.laminar * fr / (rho_i + rho_j);
  o.drho = k.mass * F * vr;
  const T base = k.ddt * fr;
  const T d_ij = rho_i - rho_j;
  const T on = k.antuono, off = T(1) - k.antuono;
  const T h_ij = on * -gdot + off * k.hydrostatic(x), h_ji = on * gdot + off * k.hydrostatic(-x);
  o.diff_i = base * (d_ij + h_ij) * inv_rho_j;
  o.diff_j = base * (h_ji - d_ij) * inv_rho_i;
  o.abs_mu = F != T(0) ? (mu < T(0) ? -mu : mu) : T(0);
  return o;
}

// One wall pair (the wall particle mirrors i and is at rest): vr = v_i . r_ij, gr = g . r_ij.
// Only s, lam (times v_i), drho and abs_mu are set.
template <class T, int D>
GRIDSPH_HD_INLINE SchemePair<T> scheme_wall_pair(const SchemeTerms<T, D>& k, T F, T r2, T vr, T gr, T rho_i, T pr_i,
                                          T c_i) {
  SchemePair<T> o;
  const T mu = k.visc.mu(vr, r2);
  const T pi_ij = k.wall_visc * k.visc.pi(vr, mu, c_i, rho_i);
  const T pr_j_raw = pr_i - gr / rho_i;  // (p_i - rho_i g . r_ij) / rho_i^2
  const T pr_j = k.eos.clamp && pr_j_raw < T(0) ? T(0) : pr_j_raw;
  o.s = -k.mass * (pr_i + pr_j + pi_ij) * F + k.wall.factor(r2);
  o.lam = k.wall_visc != T(0) && k.laminar != T(0) ? k.laminar * F * r2 / ((r2 + k.eta2) * (rho_i + rho_i)) : T(0);
  o.drho = k.mass * F * vr;
  o.diff_i = o.diff_j = T(0);
  o.abs_mu = F != T(0) ? (mu < T(0) ? -mu : mu) : T(0);
  return o;
}

// One pair of a fluid particle i and a dynamic wall particle j (its own rho_j, p / rho^2 and c):
// vr = v_ij . r_ij. Only s, lam (times v_ij), drho and abs_mu are set.
template <class T, int D>
GRIDSPH_HD_INLINE SchemePair<T> scheme_dbc_pair(const SchemeTerms<T, D>& k, T F, T r2, T vr, T rho_i, T pr_i, T c_i,
                                                T rho_j, T pr_j, T c_j) {
  SchemePair<T> o;
  const T mu = k.visc.mu(vr, r2);
  const T pi_ij = k.wall_visc * k.visc.pi(vr, mu, T(0.5) * (c_i + c_j), T(0.5) * (rho_i + rho_j));
  o.s = -k.mass * (pr_i + pr_j + pi_ij) * F + k.backstop.factor(r2);
  o.lam = k.wall_visc != T(0) && k.laminar != T(0) ? k.laminar * F * r2 / ((r2 + k.eta2) * (rho_i + rho_j)) : T(0);
  o.drho = k.mass * F * vr;
  o.diff_i = o.diff_j = T(0);
  o.abs_mu = F != T(0) ? (mu < T(0) ? -mu : mu) : T(0);
  return o;
}

// Gravity and the particle's time-step bound (before the Courant factor):
//   Monaghan (1992): min( sqrt(h/|a|), h / (c + 0.6 (alpha c + beta max|mu|)) )
//   DualSPHysics:    min( sqrt(h/|a|), h / (c + max|mu|) ), per particle (DualSPHysics takes the
//                    largest c and |mu| of all particles: a bound at least as small)
// and, with laminar viscosity, 0.125 h^2 / nu.
template <class T, int D>
GRIDSPH_HD T scheme_finish(const SchemeTerms<T, D>& k, Vec<D, T>& acc, T c_i, T max_mu) {
  for (int d = 0; d < D; ++d) acc[d] += k.gravity[d];
  const T amag = gsqrt(dot(acc, acc));
  const T dt_f = amag > T(0) ? gsqrt(k.h / amag) : T(1e30);
  const T dt_v = k.dualsphysics_dt ? k.h / (c_i + max_mu)
                                   : k.h / (c_i + T(0.6) * (k.visc.alpha * c_i + k.visc.beta * max_mu));
  return gmin(gmin(dt_f, dt_v), k.dt_nu);
}

}  // namespace gridsph
