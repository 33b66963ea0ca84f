#pragma once
// Stand-in for CUB's DeviceReduce on the emulated CUDA device: CUB's signatures, two-phase
// temporary storage and empty-input results (the operation's identity: numeric_limits max() for
// Min, lowest() for Max, 0 for Sum, `init` for Reduce) and operators (cuda::minimum's
// a < b ? a : b, cuda::maximum's a < b ? b : a). Raw device pointers only. Reduces left to right,
// so floating-point sums are deterministic but may round unlike the GPU's tree, and which NaN
// wins may differ.
#if defined(__CUDACC__)
#error "src/cuda/emu/include/cub is the emulated CUB, only for host C++ builds: it must not be on an nvcc include path"
#endif
#include <cuda_runtime.h>

#include <cstddef>
#include <iterator>
#include <limits>
#include <type_traits>

#include "gridsph_emu/cub_common.hpp"

namespace cub {

struct DeviceReduce {
  template <class InputIteratorT, class OutputIteratorT, class NumItemsT>
  static cudaError_t Min(void* d_temp_storage, size_t& temp_storage_bytes, InputIteratorT d_in,
                         OutputIteratorT d_out, NumItemsT num_items, cudaStream_t stream = 0) {
    using T = std::iter_value_t<InputIteratorT>;
    return reduce("cub::DeviceReduce::Min", d_temp_storage, temp_storage_bytes, d_in, d_out, num_items,
                  [](const T& a, const T& b) { return a < b ? a : b; }, std::numeric_limits<T>::max(), stream);
  }

  template <class InputIteratorT, class OutputIteratorT, class NumItemsT>
  static cudaError_t Max(void* d_temp_storage, size_t& temp_storage_bytes, InputIteratorT d_in,
                         OutputIteratorT d_out, NumItemsT num_items, cudaStream_t stream = 0) {
    using T = std::iter_value_t<InputIteratorT>;
    return reduce("cub::DeviceReduce::Max", d_temp_storage, temp_storage_bytes, d_in, d_out, num_items,
                  [](const T& a, const T& b) { return a < b ? b : a; }, std::numeric_limits<T>::lowest(), stream);
  }

  template <class InputIteratorT, class OutputIteratorT, class NumItemsT>
  static cudaError_t Sum(void* d_temp_storage, size_t& temp_storage_bytes, InputIteratorT d_in,
                         OutputIteratorT d_out, NumItemsT num_items, cudaStream_t stream = 0) {
    using T = std::iter_value_t<InputIteratorT>;
    return reduce("cub::DeviceReduce::Sum", d_temp_storage, temp_storage_bytes, d_in, d_out, num_items,
                  [](const auto& a, const auto& b) { return a + b; }, T{}, stream);
  }

  template <class InputIteratorT, class OutputIteratorT, class NumItemsT, class ReductionOpT, class T>
  static cudaError_t Reduce(void* d_temp_storage, size_t& temp_storage_bytes, InputIteratorT d_in,
                            OutputIteratorT d_out, NumItemsT num_items, ReductionOpT reduction_op, T init,
                            cudaStream_t stream = 0) {
    return reduce("cub::DeviceReduce::Reduce", d_temp_storage, temp_storage_bytes, d_in, d_out, num_items,
                  reduction_op, init, stream);
  }

 private:
  template <class In, class Out, class N, class Op, class T>
  static cudaError_t reduce(const char* op, void* temp, size_t& temp_bytes, In in, Out out, N num_items, Op f,
                            T init, cudaStream_t stream) {
    namespace d = gridsph_emu::detail;
    d::require_pointer<In>();
    d::require_pointer<Out>();
    size_t n = 0;
    if (const cudaError_t e = d::item_count(op, num_items, n); e != cudaSuccess) return e;
    if (temp == nullptr) {
      temp_bytes = d::kSmallTempBytes;
      return cudaSuccess;
    }
    if (const cudaError_t e = d::check_stream(op, stream); e != cudaSuccess) return e;
    if (const cudaError_t e = d::check_temp(op, temp, temp_bytes, d::kSmallTempBytes); e != cudaSuccess) return e;
    const d::Range ranges[] = {{"d_in", in, n * sizeof(*in), false},
                               {"d_out", out, sizeof(*out), true},
                               {"d_temp_storage", temp, temp_bytes, true}};
    if (const cudaError_t e = d::check_ranges(op, ranges, 3); e != cudaSuccess) return e;

    d::DeviceAccess access(op, ranges, 3);
    // The accumulator is what the operator gives, as CUB's (a sum of chars adds up in int).
    std::decay_t<decltype(f(init, *in))> acc = init;
    for (size_t i = 0; i < n; ++i) acc = f(acc, in[i]);
    *out = acc;
    return cudaSuccess;
  }
};

}  // namespace cub
