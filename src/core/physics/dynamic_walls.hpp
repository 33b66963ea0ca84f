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
// mDBC (scheme.walls = "mdbc"; English et al. 2022, DualSPHysics' mDBC): no state. Every
// evaluation, wall particle b's ghost node x_g = x_b + 2 n_b (n_b: the vector to the wall's face,
// particle field normal) gathers its fluid neighbours, and the first-order consistent interpolation
// (Liu & Liu 2006) gives the density and its gradient there, from the (D+1) x (D+1) system
//
//   [ sum V W          sum V W (x_j - x_g)^T      ] [ rho_g      ]   [ sum m W      ]
//   [ sum V grad W     sum V grad W (x_j - x_g)^T ] [ grad rho_g ] = [ sum m grad W ]
//
// (V = m / rho_j, W = W(x_g - x_j), grad = grad_g), solved in double. The wall's density is
// extrapolated back, rho_b = rho_g + grad rho_g . (x_b - x_g): the hydrostatic gradient of still
// water comes with it. Where the system is ill-conditioned (|det| < 1e-3, DualSPHysics' bound) the
// Shepard value rho_g = sum m W / sum V W with the hydrostatic difference rho_g g . (x_b - x_g) / c^2
// stands in. Like dbc's, the density is kept at least rho0. The wall's velocity: at rest under
// free slip (mDBC's first form, DualSPHysics' default; no viscosity against the walls), or the
// ghost node's Shepard velocity reversed under no slip (zero at the face). English et al.'s
// free slip, the ghost velocity mirrored (normal component reversed), doubled the divergence of
// the run-up jet along the far wall in the Lobovsky proxy: its densities went negative (4 and 18
// particles removed at H/60, grid and double). A ghost node with a kernel sum sum V W below 0.3 (outside the water, or at a splash)
// switches the wall particle off: rho0, at rest (as DualSPHysics does). A dry floor then cannot
// stop a splash whose particles' density is far below rho0 (p = 0: neither side pushes; 1-3
// particles went through the floor in the high dam break of tests/backend/dynamic_walls_test.cpp
// at dx = a/10 and a/16), so under mdbc the paper's repulsion stays on within 0.75 dx as a
// backstop (scheme_terms.hpp). Keeping such a wall particle a dbc particle instead (its density
// integrated while dry) stopped the splash too, but left wall particles above a falling water
// line with the density they last had under water: in still water they kicked the surface
// particles beside them (the largest speed 0.013 m/s after 100 s, against 4e-4 m/s at 9 s).
//
// Each function gathers the fluid neighbours of one wall particle (or of its ghost node) in cell
// order, then sorted order within a cell (for_each_near), and writes only that particle: the same
// sums on the CPU (a parallel loop over the walls) and on the GPU (one thread per wall particle).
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

// Solves A x = b (N unknowns) by Gaussian elimination with partial pivoting; returns det A (0
// when singular, x then unset). A and b are overwritten.
template <int N>
GRIDSPH_HD double solve_small(double (&A)[N][N], double (&b)[N], double (&x)[N]) {
  double det = 1;
  for (int c = 0; c < N; ++c) {
    int piv = c;
    for (int r = c + 1; r < N; ++r)
      if ((A[r][c] < 0 ? -A[r][c] : A[r][c]) > (A[piv][c] < 0 ? -A[piv][c] : A[piv][c])) piv = r;
    if (A[piv][c] == 0) return 0;
    if (piv != c) {
      for (int k = 0; k < N; ++k) {
        const double t = A[c][k];
        A[c][k] = A[piv][k];
        A[piv][k] = t;
      }
      const double t = b[c];
      b[c] = b[piv];
      b[piv] = t;
      det = -det;
    }
    det *= A[c][c];
    for (int r = c + 1; r < N; ++r) {
      const double f = A[r][c] / A[c][c];
      for (int k = c; k < N; ++k) A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int r = N - 1; r >= 0; --r) {
    double s = b[r];
    for (int k = r + 1; k < N; ++k) s -= A[r][k] * x[k];
    x[r] = s / A[r][r];
  }
  return det;
}

template <class Real, class Vel, int D>
struct WallGhostState {
  Real rho;
  Vel v[D];
};

inline constexpr double kMdbcDeterminant = 1e-3;  // below: Shepard
inline constexpr double kMdbcSubmerged = 0.3;     // a kernel sum below: switched off

// mDBC's density and velocity of wall particle b (see above).
template <class P, int D, class K>
GRIDSPH_HD WallGhostState<typename P::Real, typename P::Vel, D> mdbc_state_of(
    int b, const BoundaryView<P, D>& w, const FluidView<P, D>& f, CellTable fc, const GridFrame<D>& g,
    const K& kern, const SchemeTerms<typename P::Real, D>& k, bool no_slip) {
  using Real = typename P::Real;
  using Vel = typename P::Vel;
  WallGhostState<Real, Vel, D> off;
  off.rho = k.eos.rho0;
  for (int d = 0; d < D; ++d) off.v[d] = Vel(0);
  double n[D], nn = 0;
  Vec<D, Vel> twice_n;
  for (int d = 0; d < D; ++d) {
    n[d] = double(w.normal[d][b]);
    nn += n[d] * n[d];
    twice_n[d] = Vel(2 * n[d]);
  }
  if (!(nn > 0)) return off;
  auto pos_g = P::template load<D>(w.x, w.cell, b);
  P::advance(pos_g, twice_n, 1.0, g);  // through the policy: grid's ghost is cell + offset too
  const Vec<D, int32_t> cg = P::cell_of(pos_g, g);
  if (!g.inside(cg)) return off;
  constexpr int N = D + 1;
  double A[N][N] = {}, rhs[N] = {}, vsum[D] = {};
  const double mass = double(k.mass);
  for_each_near<P, D>(f, fc.start, g, cg, pos_g, Real(kern.support2), -1, [&](int j, const auto& rgj, Real r2) {
    const double W = double(kern.w(r2)), F = double(kern.grad_factor(r2)), V = mass / double(f.rho[j]);
    double r[D];
    for (int d = 0; d < D; ++d) r[d] = double(rgj[d]);  // x_g - x_j: grad_g W = F r
    A[0][0] += V * W;
    rhs[0] += mass * W;
    for (int d = 0; d < D; ++d) {
      A[0][1 + d] -= V * W * r[d];
      A[1 + d][0] += V * F * r[d];
      for (int e = 0; e < D; ++e) A[1 + d][1 + e] -= V * F * r[d] * r[e];
      rhs[1 + d] += mass * F * r[d];
      vsum[d] += V * W * double(f.v[d][j]);
    }
  });
  const double S = A[0][0];
  if (!(S >= kMdbcSubmerged)) return off;
  const double shepard = rhs[0] / S;
  double x[N] = {};
  const double det = solve_small<N>(A, rhs, x);
  double rho;
  if ((det < 0 ? -det : det) >= kMdbcDeterminant) {
    rho = x[0];
    for (int d = 0; d < D; ++d) rho -= 2 * n[d] * x[1 + d];
  } else {
    double gb = 0;  // g . (x_b - x_g)
    for (int d = 0; d < D; ++d) gb -= 2 * double(k.gravity[d]) * n[d];
    const double c = double(k.eos.sound_speed(Real(shepard)));
    rho = shepard + shepard * gb / (c * c);
  }
  WallGhostState<Real, Vel, D> out;
  out.rho = gmax(Real(rho), k.eos.rho0);
  for (int d = 0; d < D; ++d) out.v[d] = no_slip ? Vel(-vsum[d] / S) : Vel(0);
  return out;
}

// A wall's density advanced by dt at rate drho from rho_start, never below rho0 (DualSPHysics
// clamps its boundary density the same way, so that a wall never draws fluid in).
template <class Real>
GRIDSPH_HD_INLINE Real advance_wall_density(Real rho_start, Real drho, Real dt, Real rho0) {
  return gmax(rho_start + dt * drho, rho0);
}

// A wall particle's periodic image (the copy of it in a halo cell beyond the other end of a
// periodic axis, particles/host_particles.hpp) takes the state of its original, whose ghost node
// and fluid neighbours are complete (the image's are cut by the halo's edge): density, pressure,
// velocity and drho/dt, so that the images also advance as their originals do.
template <class P, int D>
GRIDSPH_HD_INLINE void copy_wall_state(const BoundaryView<P, D>& w, typename P::Real* wall_drho, int image,
                                       int original) {
  w.rho[image] = w.rho[original];
  w.p[image] = w.p[original];
  for (int d = 0; d < D; ++d) w.v[d][image] = w.v[d][original];
  wall_drho[image] = wall_drho[original];
}

}  // namespace gridsph
