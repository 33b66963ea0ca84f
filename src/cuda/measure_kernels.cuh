#pragma once
// The measurements' kernels (model/measure_query.hpp): one thread per sample point, one thread per
// fluid particle for the flow gates, each calling the shared sums of core/measure_sums.hpp that the
// CPU backend calls. The gates' sums are integers, so their atomic adds give the same total in any
// order.
#include <cuda_runtime.h>

#include <cstdint>

#include "core/measure_sums.hpp"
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

template <class P, int D>
__global__ void gate_sums_kernel(FluidView<P, D> f, GridFrame<D> g, const FlowGate* gates, int n_gates, double mass,
                                 unsigned long long* sums) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n) return;
  gate_contributions<P, D>(f, i, g, gates, n_gates, mass, [sums](int slot, int64_t v) {
    if (v != 0) atomicAdd(sums + slot, static_cast<unsigned long long>(v));  // two's complement: sums wrap exactly
  });
}

}  // namespace
}  // namespace gridsph::cuda_detail
