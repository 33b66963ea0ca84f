#pragma once
// The CUDA backend's kernels: one thread per particle (or cell), each calling the shared
// per-particle physics of core/ (interaction.hpp, integrate.hpp), exactly what the CPU backend
// calls. Host code launches them through cuda/launch.cuh.
#include <cuda_runtime.h>

#include <cstdint>

#include "core/constants.hpp"
#include "core/hd.hpp"
#include "core/integrate.hpp"
#include "core/interaction.hpp"
#include "core/particle_bin.hpp"
#include "core/particle_fields.hpp"
#include "core/particle_view.hpp"

namespace gridsph::cuda_detail {
namespace {  // each per-policy translation unit has its own copy

constexpr int kBlockPair = 128;  // density and force kernels (register-heavy gathers)
constexpr int kBlock = 256;      // everything else
constexpr int kMeasureRowBlock = 64;  // a measure's row of cells: a few cells' particles

inline int blocks_for(int64_t n, int bs) { return int((n + bs - 1) / bs); }

// The bin of every particle (core/particle_bin.hpp: its linear cell, or ncells for a particle to
// remove) and its sort key (bin, id) as one 64-bit word; *lost counts the removed.
template <class P, int D>
__global__ void bin_kernel(FluidView<P, D> f, GridFrame<D> g, typename P::Real rho_min, typename P::Real rho_max,
                           int32_t ncells, int id_bits, uint64_t* keys, int* lost) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n) return;
  const int32_t bin = bin_of<P, D>(f, i, g, rho_min, rho_max, ncells);
  f.lin[i] = bin;
  keys[i] = (uint64_t(uint32_t(bin)) << id_bits) | uint64_t(f.id[i]);
  if (bin == ncells) atomicAdd(lost, 1);
}

__global__ void iota_kernel(int32_t* out, int n) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) out[i] = i;
}

// start[c] = first sorted particle with lin >= c (lower bound), for c = 0 .. ncells; so
// start[c] .. start[c+1] is cell c's range and start[ncells] = n.
__global__ void cell_start_kernel(const int32_t* __restrict__ sorted_lin, int n, int ncells,
                                  int32_t* __restrict__ start) {
  const int c = blockIdx.x * blockDim.x + threadIdx.x;
  if (c > ncells) return;
  int lo = 0, hi = n;
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (sorted_lin[mid] < c) lo = mid + 1;
    else hi = mid;
  }
  start[c] = lo;
}

// dst[k] = src[perm[k]] for k < dst.n, every field of the list that the reorder carries
// (kPermuted); the others are recomputed every step.
template <class P, int D>
__global__ void gather_kernel(FluidView<P, D> src, FluidView<P, D> dst, const int32_t* __restrict__ perm) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= dst.n) return;
  const int j = perm[k];
  for_each_fluid_field<P, D>(
      [k, j](auto tag, auto* from, auto* to) {
        if constexpr (decltype(tag)::flags & kPermuted) to[k] = from[j];
      },
      src, dst);
}

template <class P, int D>
__global__ void __launch_bounds__(kBlockPair)
    density_kernel(FluidView<P, D> f, CellTable fc, BoundaryView<P, D> b, CellTable bc, GridFrame<D> g,
                   Constants<typename P::Real, D> k) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n) return;
  const auto rho = density_of<P, D>(i, f, fc, b, bc, g, k);
  f.rho[i] = rho;
  f.p[i] = k.eos.pressure(rho);
}

template <class P, int D>
__global__ void kick_kernel(FluidView<P, D> f, double half_dt) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < f.n && !f.ghost[i]) kick<P, D>(i, f, half_dt);  // a ghost's velocity comes from its owner
}

template <class P, int D>
__global__ void __launch_bounds__(kBlockPair)
    force_kernel(FluidView<P, D> f, CellTable fc, BoundaryView<P, D> b, CellTable bc, GridFrame<D> g,
                 Constants<typename P::Real, D> k, int* bad) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n) return;
  const auto r = force_of<P, D>(i, f, fc, b, bc, g, k);
  bool ok = gisfinite(double(r.dt)) && gisfinite(double(f.rho[i]));
  for (int d = 0; d < D; ++d) {
    f.a[d][i] = r.a[d];
    ok = ok && gisfinite(double(r.a[d]));
  }
  if (f.ghost[i]) {  // its owner counts it: out of the minimum and the non-finite count
    f.dtc[i] = typename P::Real(1e30);
    return;
  }
  f.dtc[i] = r.dt;
  if (!ok) atomicAdd(bad, 1);
}

template <class P, int D>
__global__ void kick_drift_kernel(FluidView<P, D> f, double dt, GridFrame<D> g) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < f.n && !f.ghost[i]) kick_drift<P, D>(i, f, dt, g);  // ghosts are dropped before the next step
}

}  // namespace
}  // namespace gridsph::cuda_detail
