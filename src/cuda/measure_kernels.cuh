#pragma once
// The measurements' kernels (model/measure_query.hpp): one thread per sample point, one thread per
// fluid particle for the flow gates and the wall parts, each calling the shared sums of core/measure_sums.hpp that the
// CPU backend calls. The gates' sums are integers, so their atomic adds give the same total in any
// order.
#include <cuda_runtime.h>

#include <cstdint>

#include "core/measure_sums.hpp"
#include "core/wall_force_sums.hpp"
#include "core/particle_view.hpp"

namespace gridsph::cuda_detail {
namespace {

template <class P, int D, class K>
__global__ void point_sums_kernel(FluidView<P, D> f, const int32_t* start, GridFrame<D> g, CellBox<D> own, K kern,
                                  double mass, const double* points, int n_points, double* out) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= n_points) return;
  point_sums<P, D>(f, start, g, own, kern, mass, points + 3 * k, out + size_t(k) * kPointSums);
}

// One thread per fluid particle; each gate and part first checks the particle's cell against its
// cell box.
template <class P, int D>
__global__ void gate_sums_kernel(FluidView<P, D> f, GridFrame<D> g, const FlowGate* gates, int n_gates, double mass,
                                 unsigned long long* sums) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n) return;
  const Vec<D, int32_t> c = g.unlinear(f.lin[i]);
  for (int k = 0; k < n_gates; ++k) {
    Vec<D, int32_t> lo, hi;
    if (!gate_cells<D>(gates[k], g, lo, hi) || !in_cells<D>(c, lo, hi)) continue;
    gate_contribution<P, D>(f, i, g, gates[k], k, mass, [sums](int slot, int64_t v) {
      if (v != 0) atomicAdd(sums + slot, static_cast<unsigned long long>(v));  // two's complement: sums wrap exactly
    });
  }
}

template <class P, int D, class K>
__global__ void part_sums_kernel(FluidView<P, D> f, BoundaryView<P, D> b, const int32_t* bstart, GridFrame<D> g,
                                 K kern, Constants<typename P::Real, D> kc, SchemeTerms<typename P::Real, D> st,
                                 int paper, const ForcePart* parts, int n_parts, double mass, unsigned long long* sums) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n) return;
  const Vec<D, int32_t> c = g.unlinear(f.lin[i]);
  for (int k = 0; k < n_parts; ++k) {
    Vec<D, int32_t> lo, hi;
    if (!part_cells<D>(parts[k], g, lo, hi) || !in_cells<D>(c, lo, hi)) continue;
    wall_force_contribution<P, D>(i, f, b, bstart, g, kern, kc, st, paper, parts[k], k, mass, [sums](int slot, int64_t v) {
      atomicAdd(sums + slot, static_cast<unsigned long long>(v));
    });
  }
}

}  // namespace
}  // namespace gridsph::cuda_detail
