#pragma once
// The CUDA backend's kernels for the configurable scheme ([scheme], docs/physics.md): one thread
// per particle, each calling the shared per-particle physics of core/physics (scheme_gather.hpp,
// integrate.hpp), what the CPU backend's sweep is tested against. K is the kernel type: the host
// picks the instance with with_kernel (core/physics/kernel_list.hpp).
#include <cuda_runtime.h>

#include <cstdint>

#include "core/hd.hpp"
#include "core/integrate.hpp"
#include "core/physics/dynamic_walls.hpp"
#include "core/physics/scheme_gather.hpp"
#include "core/physics/shifting.hpp"
#include "cuda/cuda_kernels.cuh"

namespace gridsph::cuda_detail {
namespace {  // each per-policy translation unit has its own copy

// The density of the step's positions (summation with kernel K; a continuity density is already
// there, or, with leapfrog, completed by its first half kick with the last drho/dt) and the EOS.
template <class P, int D, class K>
__global__ void __launch_bounds__(kBlockPair)
    scheme_density_kernel(FluidView<P, D> f, CellTable fc, BoundaryView<P, D> b, CellTable bc, GridFrame<D> g,
                          K kern, SchemeTerms<typename P::Real, D> k, bool summation,
                          const typename P::Real* last_drho, double half_dt) {
  using Real = typename P::Real;
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n) return;
  const Real rho = summation ? density_of_with<P, D, K>(i, f, fc, b, bc, g, kern, k.mass)
                   : last_drho ? f.rho[i] + Real(half_dt) * last_drho[i]
                               : f.rho[i];
  f.rho[i] = rho;
  f.p[i] = k.eos.pressure(rho);
}

// Momentum, viscosity, continuity and diffusion, gravity and the time-step bound.
template <class P, int D, class K>
__global__ void __launch_bounds__(kBlockPair)
    scheme_force_kernel(FluidView<P, D> f, CellTable fc, BoundaryView<P, D> b, CellTable bc, GridFrame<D> g, K kern,
                        SchemeTerms<typename P::Real, D> k, typename P::Real* drho, int* bad,
                        GradientArrays<typename P::Real, D> G) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n) return;
  const auto r = scheme_force_of<P, D, K>(i, f, fc, b, bc, g, kern, k, G);
  bool ok = gisfinite(double(r.dt)) && gisfinite(double(f.rho[i])) && gisfinite(double(r.drho));
  for (int d = 0; d < D; ++d) {
    f.a[d][i] = r.a[d];
    ok = ok && gisfinite(double(r.a[d]));
  }
  drho[i] = r.drho;
  if (f.ghost[i]) {  // its owner counts it: out of the minimum and the non-finite count
    f.dtc[i] = typename P::Real(1e30);
    return;
  }
  f.dtc[i] = r.dt;
  if (!ok) atomicAdd(bad, 1);
}

// Antuono's renormalised density gradient of every particle (core/physics/density_gradient.hpp).
template <class P, int D, class K>
__global__ void __launch_bounds__(kBlockPair)
    gradient_kernel(FluidView<P, D> f, CellTable fc, GridFrame<D> g, K kern, typename P::Real mass,
                    GradientArrays<typename P::Real, D> G) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n) return;
  const auto Gi = gradient_of<P, D, K>(i, f, fc, g, kern, mass);
  for (int d = 0; d < D; ++d) G.d[d][i] = Gi[d];
}

// Particle shifting's grad C (zero at the free surface) and velocity gradient of every particle
// (core/physics/shifting.hpp).
template <class P, int D, class K>
__global__ void __launch_bounds__(kBlockPair)
    shift_sums_kernel(FluidView<P, D> f, CellTable fc, BoundaryView<P, D> b, CellTable bc, GridFrame<D> g, K kern,
                      ShiftTerms<typename P::Real, D> k, ShiftArrays<typename P::Real, D> out) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < f.n) shift_sums_of<P, D, K>(i, f, fc, b, bc, g, kern, k, out);
}

// The shift after the step's drift.
template <class P, int D>
__global__ void shift_kernel(FluidView<P, D> f, ShiftArrays<typename P::Real, D> s, double coef_h, double dt,
                             GridFrame<D> g) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < f.n && !f.ghost[i]) apply_shift<P, D>(i, f, s, coef_h, dt, g);  // ghosts: dropped next step
}

// Dynamic walls (core/physics/dynamic_walls.hpp): the first density (first), mDBC's density and
// velocity (mdbc), the pressure and drho/dt of each wall particle.
template <class P, int D, class K>
__global__ void __launch_bounds__(kBlockPair)
    wall_pass_kernel(BoundaryView<P, D> w, FluidView<P, D> f, CellTable fc, GridFrame<D> g, K kern,
                     SchemeTerms<typename P::Real, D> k, typename P::Real* wall_drho, bool first, bool mdbc,
                     bool no_slip) {
  const int b = blockIdx.x * blockDim.x + threadIdx.x;
  if (b >= w.n) return;
  if (first) w.rho[b] = wall_initial_density_of<P, D, K>(b, w, f, fc, g, kern, k);
  if (mdbc) {
    const auto s = mdbc_state_of<P, D, K>(b, w, f, fc, g, kern, k, no_slip);
    w.rho[b] = s.rho;  // rho0 and at rest when not submerged
    for (int d = 0; d < D; ++d) w.v[d][b] = s.v[d];
  }
  w.p[b] = k.eos.pressure(w.rho[b]);
  wall_drho[b] = mdbc ? typename P::Real(0) : wall_continuity_of<P, D, K>(b, w, f, fc, g, kern, k);
}

// Periodic axes: each wall image takes its original's state (pairs: image, original, ...).
template <class P, int D>
__global__ void wall_images_kernel(BoundaryView<P, D> w, typename P::Real* wall_drho, const int32_t* pairs, int n) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k < n) copy_wall_state<P, D>(w, wall_drho, pairs[2 * k], pairs[2 * k + 1]);
}

// The walls' density over dt from rho_start (rho_start may be w.rho itself).
template <class P, int D>
__global__ void advance_walls_kernel(BoundaryView<P, D> w, const typename P::Real* rho_start,
                                     const typename P::Real* wall_drho, typename P::Real dt,
                                     typename P::Real rho0) {
  const int b = blockIdx.x * blockDim.x + threadIdx.x;
  if (b < w.n) w.rho[b] = advance_wall_density(rho_start[b], wall_drho[b], dt, rho0);
}

// Leapfrog's second half kick and drift, and a continuity density's second half kick (its drho/dt
// kept in last_drho for the next step's first).
template <class P, int D>
__global__ void scheme_leapfrog_kernel(FluidView<P, D> f, const typename P::Real* drho, typename P::Real* last_drho,
                                       double dt, GridFrame<D> g) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n || f.ghost[i]) return;  // ghosts are dropped before the next step
  kick_drift<P, D>(i, f, dt, g);
  if (drho) {
    f.rho[i] = f.rho[i] + typename P::Real(0.5 * dt) * drho[i];
    last_drho[i] = drho[i];
  }
}

// The symplectic predictor and corrector (core/integrate.hpp); v_n: D pointers.
template <class P, int D>
struct VelArrays {
  typename P::Vel* d[D];
};

template <class P, int D>
__global__ void symplectic_predict_kernel(FluidView<P, D> f, VelArrays<P, D> v_n, typename P::Real* rho_n,
                                          const typename P::Real* drho, double dt, GridFrame<D> g) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < f.n && !f.ghost[i]) symplectic_predict<P, D>(i, f, v_n.d, rho_n, drho, dt, g);  // ghosts: remade
}

template <class P, int D>
__global__ void symplectic_correct_kernel(FluidView<P, D> f, VelArrays<P, D> v_n, const typename P::Real* rho_n,
                                          const typename P::Real* drho, double dt, GridFrame<D> g) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < f.n && !f.ghost[i]) symplectic_correct<P, D>(i, f, v_n.d, rho_n, drho, dt, g);
}

template <class P, int D>
__global__ void verlet_kernel(FluidView<P, D> f, VelArrays<P, D> v_old, typename P::Real* rho_old,
                              const typename P::Real* drho, double dt, bool euler, GridFrame<D> g) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < f.n && !f.ghost[i]) verlet_step<P, D>(i, f, v_old.d, rho_old, drho, dt, euler, g);  // ghosts: dropped
}

// dst[k] = src[perm[k]]: an array the field list's reorder does not carry (a continuity density,
// a symplectic step's start values).
template <class T>
__global__ void gather_array_kernel(const T* __restrict__ src, T* __restrict__ dst, const int32_t* __restrict__ perm,
                                    int n) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k < n) dst[k] = src[perm[k]];
}

// dst[idx[k]] = src[k]: values received for a selection's slots.
template <class T>
__global__ void scatter_array_kernel(const T* __restrict__ src, T* __restrict__ dst, const int32_t* __restrict__ idx,
                                     int n) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k < n) dst[idx[k]] = src[k];
}

// dst[k] = src[idx[k]] as a double, and the reverse: a wall's state in transit to a neighbour
// (HaloStore::pack_walls; every Real and Vel round-trips through a double).
template <class T>
__global__ void gather_as_double_kernel(const T* __restrict__ src, double* __restrict__ dst,
                                        const int32_t* __restrict__ idx, int n) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k < n) dst[k] = double(src[idx[k]]);
}
template <class T>
__global__ void scatter_from_double_kernel(const double* __restrict__ src, T* __restrict__ dst,
                                           const int32_t* __restrict__ idx, int n) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k < n) dst[idx[k]] = T(src[k]);
}

}  // namespace
}  // namespace gridsph::cuda_detail
