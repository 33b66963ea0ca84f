#pragma once
// Particle shifting (scheme.shifting = "fickian"): Lind et al. (2012)'s Fickian shift as
// DualSPHysics applies it (Skillen et al. 2013's form), written once for every policy, dimension
// and kernel. After each step's drift a fluid particle moves on by
//
//   dr_i = -A h |v_i| dt grad C_i,   grad C_i = sum_j V_j grad_i W_ij = sum_j V_j F r_ij
//
// (V_j = m / rho_j, F = (dW/dr)/r, over fluid and wall neighbours; a wall particle's volume is
// m / rho0, a wall being the lattice of fluid it replaces), that is, down the gradient of the
// particle concentration: towards where the particles are sparse. It keeps the particles from
// lining up along the streamlines of a stagnation point (the Taylor-Green vortex's lattice
// breaks up within 0.1 s without it: docs/results.md), and the shift is of order dt |v| h |grad C|,
// second order in the particle spacing where the distribution is smooth, so a consistent flow is
// not changed. At the free surface grad C points into the fluid whatever the spacing, so a
// particle whose divergence of position
//
//   div r_i = -sum_j V_j F r_ij . r_ij    (about D inside the fluid, near D/2 at a free surface)
//
// is below `shifting_surface` times D is not shifted (DualSPHysics' ShiftTFS: 1.5 in 2D, 2.75 in
// 3D; here 0.75 D by default). The velocity is carried to the new position to first order,
// v_i += (dr_i . grad) v_i with grad v_i = sum_j V_j (v_j - v_i) (x) grad_i W_ij over the fluid
// neighbours (Lind et al. correct it so; DualSPHysics does not); the density is not corrected.
//
// The sums are taken in the step's last force evaluation (the symplectic corrector's, at the
// half-step positions), so the shift needs no state of its own: nothing sorted, migrated or saved.
// A pair gives both particles the same -F r^2 and opposite F r_ij, times the other's volume, so
// the CPU's symmetric sweep (cpu/shift_half.hpp) evaluates it once; the CUDA backend gathers it
// (shift_sums_of below).
#include "core/neighbour_rows.hpp"
#include "core/params.hpp"
#include "core/particle_view.hpp"
#include "core/vec.hpp"

namespace gridsph {

// grad C per particle, one array per axis, zero where the particle is at the free surface, and the
// velocity gradient dv_a/dx_b in gv[a * D + b]. By value into a CUDA kernel.
template <class Real, int D>
struct ShiftArrays {
  Real* d[D] = {};
  Real* gv[D * D] = {};
};

template <class T, int D>
struct ShiftTerms {
  T mass;        // m
  T wall_vol;    // a wall particle's volume m / rho0
  T surface;     // div r below this (shifting_surface * D): the free surface, not shifted
  double coef_h; // A h [m]: the shift is -A h |v| dt grad C (apply_shift; both backends take it from here)
  static ShiftTerms make(const PhysicsParams& p) {
    ShiftTerms s;
    s.mass = T(p.mass);
    s.wall_vol = T(p.mass / p.rho0);
    s.surface = T(p.shifting_surface * D);
    s.coef_h = p.shifting_coef * p.h;
    return s;
  }
};

// One pair's share before the other particle's volume: g[] += F r_ij (i's; j's is -F r_ij) and
// div += -F r^2 (both); with the velocity difference v_j - v_i, gv[a D + b] = (v_j - v_i)_a F r_ij,b
// (both: (v_i - v_j)_a F r_ji,b is the same).
template <class T, int D>
GRIDSPH_HD_INLINE void concentration_pair(T F, const Vec<D, T>& r, T r2, T* g, T& div) {
  for (int d = 0; d < D; ++d) g[d] = F * r[d];
  div = -F * r2;
}
template <class T, int D>
GRIDSPH_HD_INLINE void velocity_gradient_pair(const T* g, const T* dv_ji, T* gv) {
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) gv[a * D + b] = dv_ji[a] * g[b];
}

// grad C with the free surface's particles zeroed.
template <class T, int D>
GRIDSPH_HD_INLINE Vec<D, T> surface_masked(const ShiftTerms<T, D>& k, const T* g, T div) {
  Vec<D, T> out;
  const bool inside = div >= k.surface;
  for (int d = 0; d < D; ++d) out[d] = inside ? g[d] : T(0);
  return out;
}

// grad C_i (fluid and wall neighbours) and the velocity gradient (fluid neighbours) of particle i
// by gathering (CUDA; the CPU sweep's reference), into s's arrays at i.
template <class P, int D, class K>
GRIDSPH_HD void shift_sums_of(int i, const FluidView<P, D>& f, CellTable fc, const BoundaryView<P, D>& b,
                              CellTable bc, const GridFrame<D>& g, const K& kern,
                              const ShiftTerms<typename P::Real, D>& k, const ShiftArrays<typename P::Real, D>& s) {
  using Real = typename P::Real;
  const auto pos_i = P::template load<D>(f.x, f.cell, i);
  const Vec<D, int32_t> ci = g.unlinear(f.lin[i]);
  Real gc[D] = {}, div = Real(0), gv[D * D] = {};
  for_each_near<P, D>(f, fc.start, g, ci, pos_i, Real(kern.support2), i, [&](int j, const auto& rij, Real r2) {
    Vec<D, Real> rv;
    for (int d = 0; d < D; ++d) rv[d] = Real(rij[d]);
    Real pg[D], pd, dv[D], pv[D * D];
    concentration_pair<Real, D>(kern.grad_factor(r2), rv, r2, pg, pd);
    for (int d = 0; d < D; ++d) dv[d] = Real(f.v[d][j] - f.v[d][i]);
    velocity_gradient_pair<Real, D>(pg, dv, pv);
    const Real vol = k.mass * (Real(1) / f.rho[j]);
    for (int d = 0; d < D; ++d) gc[d] += vol * pg[d];
    div += vol * pd;
    for (int e = 0; e < D * D; ++e) gv[e] += vol * pv[e];
  });
  if (b.n > 0)
    for_each_near<P, D>(b, bc.start, g, ci, pos_i, Real(kern.support2), -1, [&](int, const auto& rij, Real r2) {
      Vec<D, Real> rv;
      for (int d = 0; d < D; ++d) rv[d] = Real(rij[d]);
      Real pg[D], pd;
      concentration_pair<Real, D>(kern.grad_factor(r2), rv, r2, pg, pd);
      for (int d = 0; d < D; ++d) gc[d] += k.wall_vol * pg[d];
      div += k.wall_vol * pd;
    });
  const auto m = surface_masked<Real, D>(k, gc, div);
  for (int d = 0; d < D; ++d) s.d[d][i] = m[d];
  for (int e = 0; e < D * D; ++e) s.gv[e][i] = gv[e];
}

// The shift of particle i after the step's drift, in the policy's position arithmetic (as the
// drift: P::advance with the shift as a velocity over dt): dr = -A h |v_i| dt grad C_i; the
// velocity carried to the new position to first order, v_i += (dr . grad) v_i.
template <class P, int D>
GRIDSPH_HD_INLINE void apply_shift(int i, const FluidView<P, D>& f, const ShiftArrays<typename P::Real, D>& s,
                                   double coef_h, double dt, const GridFrame<D>& g) {
  using Vel = typename P::Vel;
  double v2 = 0;
  for (int d = 0; d < D; ++d) v2 += double(f.v[d][i]) * double(f.v[d][i]);
  const double scale = -coef_h * gsqrt(v2);
  Vec<D, Vel> u;
  for (int d = 0; d < D; ++d) u[d] = Vel(scale * double(s.d[d][i]));
  auto pos = P::template load<D>(f.x, f.cell, i);
  P::advance(pos, u, dt, g);
  P::template store<D>(f.x, f.cell, i, pos);
  for (int a = 0; a < D; ++a) {
    double dv = 0;
    for (int b = 0; b < D; ++b) dv += double(s.gv[a * D + b][i]) * (double(u[b]) * dt);
    f.v[a][i] = f.v[a][i] + Vel(dv);
  }
}

}  // namespace gridsph
