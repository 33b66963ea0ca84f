#pragma once
// The measurements' kernels (model/measure_query.hpp): one thread per sample point, and for the
// flow gates and the wall parts one thread per fluid particle of the cells around them, each
// calling the shared sums of core/measure_sums.hpp that the CPU backend calls. The gates' sums are integers, so their atomic adds give the same total in any
// order.
#include <cuda_runtime.h>

#include <cstdint>

#include "core/fluid_totals.hpp"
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

// A gate's and a wall part's sums visit only the particles of the cells around them, as on the
// CPU: one block per row of x of their cell box (lo .. hi), its threads striding over the row's
// particles.
template <class P, int D>
__global__ void gate_sums_kernel(FluidView<P, D> f, const int32_t* start, GridFrame<D> g, FlowGate gate, int k,
                                 Vec<D, int32_t> lo, Vec<D, int32_t> hi, double mass, unsigned long long* sums) {
  int32_t b, e;
  row_in_cells<D>(g, start, lo, hi, int64_t(blockIdx.x), b, e);
  for (int i = b + int(threadIdx.x); i < e; i += int(blockDim.x))
    gate_contribution<P, D>(f, i, g, gate, k, mass, [sums](int slot, int64_t v) {
      if (v != 0) atomicAdd(sums + slot, static_cast<unsigned long long>(v));  // two's complement: sums wrap exactly
    });
}

template <class P, int D, class K>
__global__ void part_sums_kernel(FluidView<P, D> f, const int32_t* start, BoundaryView<P, D> b_view,
                                 const int32_t* bstart, GridFrame<D> g, K kern, Constants<typename P::Real, D> kc,
                                 SchemeTerms<typename P::Real, D> st, int paper, ForcePart part, int k,
                                 Vec<D, int32_t> lo, Vec<D, int32_t> hi, double mass, unsigned long long* sums) {
  int32_t b, e;
  row_in_cells<D>(g, start, lo, hi, int64_t(blockIdx.x), b, e);
  for (int i = b + int(threadIdx.x); i < e; i += int(blockDim.x))
    wall_force_contribution<P, D>(i, f, b_view, bstart, g, kern, kc, st, paper, part, k, mass, [sums](int slot, int64_t v) {
      atomicAdd(sums + slot, static_cast<unsigned long long>(v));
    });
}

// The fluid's totals (core/fluid_totals.hpp): each thread adds up the particles of its stride
// first, so that the atomics are per thread, not per particle. The sums are integers and the
// maxima are keys of the same order, so the atomics give the same result in any order.
constexpr int kTotalsBlocks = 256;
template <class P, int D>
__global__ void totals_kernel(FluidView<P, D> f, const int32_t* start, GridFrame<D> g, FluidTotals q,
                              unsigned long long* sums, unsigned long long* maxima) {
  int64_t sum[kTotalSums];
  for (int k = 0; k < kTotalSums; ++k) sum[k] = 0;
  double most[kTotalMaxima];
  bool any[kTotalMaxima] = {false, false};
  for (int k = 0; k < kTotalMaxima; ++k) most[k] = 0;
  const int stride = int(gridDim.x * blockDim.x);
  for (int i = int(blockIdx.x * blockDim.x + threadIdx.x); i < f.n; i += stride)
    totals_contribution<P, D>(
        f, start, g, q, i,
        [&](int k, double v) {
          if (!any[k] || v > most[k]) most[k] = v;
          any[k] = true;
        },
        [&](int k, int64_t v) { sum[k] += v; });
  for (int k = 0; k < kTotalSums; ++k)
    if (sum[k] != 0) atomicAdd(sums + k, static_cast<unsigned long long>(sum[k]));  // two's complement
  for (int k = 0; k < kTotalMaxima; ++k)
    if (any[k]) atomicMax(maxima + k, static_cast<unsigned long long>(max_key(most[k])));
}

}  // namespace
}  // namespace gridsph::cuda_detail
