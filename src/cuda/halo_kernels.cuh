#pragma once
// Kernels of the CUDA backend's halo store (particles/halo_store.hpp): the exchange of a
// decomposed run selects, packs and unpacks particles on the device, and only packed particles
// cross to the host (through pinned staging). The packed layout is the field list's, as on the
// host (particles/host_packing.hpp): component after component, `n` values each.
#include <cuda_runtime.h>

#include <cstdint>
#include <cstring>
#include <type_traits>

#include "core/constants.hpp"
#include "core/particle_bin.hpp"
#include "core/particle_fields.hpp"
#include "core/particle_view.hpp"

namespace gridsph::cuda_detail {
namespace {  // each per-policy translation unit has its own copy

// keep[i]: an own particle that stays; lost[i]: an own particle to remove (it left the domain,
// or its density its range). Ghosts are neither.
template <class P, int D>
__global__ void classify_drop_kernel(FluidView<P, D> f, GridFrame<D> g, typename P::Real rho_min,
                                     typename P::Real rho_max, int32_t ncells, uint8_t* keep, uint8_t* lost) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n) return;
  const bool out = bin_of<P, D>(f, i, g, rho_min, rho_max, ncells) == ncells;
  keep[i] = !f.ghost[i] && !out;
  lost[i] = !f.ghost[i] && out;
}

// Where particle i's cell lies on `axis` against [lo, hi]: below, inside (keep) or above.
template <class P, int D>
__global__ void classify_axis_kernel(FluidView<P, D> f, GridFrame<D> g, int axis, int lo, int hi, uint8_t* keep,
                                     uint8_t* below, uint8_t* above) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n) return;
  const int32_t c = P::cell_of(P::template load<D>(f.x, f.cell, i), g)[axis];
  below[i] = c < lo;
  above[i] = c > hi;
  keep[i] = c >= lo && c <= hi;
}

template <class P, int D>
__global__ void layer_kernel(FluidView<P, D> f, GridFrame<D> g, int axis, int layer, uint8_t* in_layer) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n) return;
  in_layer[i] = P::cell_of(P::template load<D>(f.x, f.cell, i), g)[axis] == layer;
}

// The packed layout's one walk, shared by pack and unpack (which copy in opposite directions):
// copy(&field[i], slot, bytes) for every field with any of `flags`, slot being particle k's
// place in that field's block of the message (n values per block, blocks in field-list order).
template <class P, int D, class Byte, class Copy>
__device__ void walk_packed(const FluidView<P, D>& f, int i, int k, int n, unsigned flags, Byte* message,
                            Copy copy) {
  size_t off = 0;
  for_each_fluid_field<P, D>(
      [&](auto tag, auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if (!(tag.flags & flags)) return;
        copy(&p[i], message + off + size_t(k) * sizeof(T), sizeof(T));
        off += size_t(n) * sizeof(T);
      },
      f);
}

// out <- the fields with any of `flags` of the particles idx[0 .. n).
template <class P, int D>
__global__ void pack_kernel(FluidView<P, D> f, const int32_t* __restrict__ idx, int n, unsigned flags,
                            unsigned char* __restrict__ out) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= n) return;
  walk_packed<P, D>(f, idx[k], k, n, flags, out,
                    [](const void* field, unsigned char* slot, size_t bytes) { memcpy(slot, field, bytes); });
}

// The particles idx[0 .. n) <- in (the fields of `flags`).
template <class P, int D>
__global__ void unpack_kernel(FluidView<P, D> f, const int32_t* __restrict__ idx, int n, unsigned flags,
                              const unsigned char* __restrict__ in) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= n) return;
  walk_packed<P, D>(f, idx[k], k, n, flags, in,
                    [](void* field, const unsigned char* slot, size_t bytes) { memcpy(field, slot, bytes); });
}

// Appended particles n0 .. n0 + n: what a message does not carry (recomputed this step), and
// whether they are ghosts.
template <class P, int D>
__global__ void append_init_kernel(FluidView<P, D> f, int n0, int n, typename P::Real rho0, uint8_t ghost) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= n) return;
  const int i = n0 + k;
  f.rho[i] = rho0;
  f.p[i] = typename P::Real(0);
  f.dtc[i] = typename P::Real(0);
  f.lin[i] = 0;
  f.ghost[i] = ghost;
  for (int d = 0; d < D; ++d) f.a[d][i] = typename P::Real(0);
}

// dst[k] <- src[idx[k]] for k < n, the fields of `flags` (the compaction of a removal).
template <class P, int D>
__global__ void gather_fields_kernel(FluidView<P, D> src, FluidView<P, D> dst, const int32_t* __restrict__ idx, int n,
                                     unsigned flags) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= n) return;
  const int j = idx[k];
  for_each_fluid_field<P, D>(
      [&](auto tag, auto* from, auto* to) {
        if (tag.flags & flags) to[k] = from[j];
      },
      src, dst);
}

__global__ void invert_kernel(const int32_t* __restrict__ perm, int n, int32_t* __restrict__ inv) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k < n) inv[perm[k]] = k;
}

__global__ void remap_kernel(const int32_t* __restrict__ inv, int32_t* idx, int n) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k < n) idx[k] = inv[idx[k]];
}

}  // namespace
}  // namespace gridsph::cuda_detail
