#pragma once
// Stand-in for CUB's DeviceScan prefix sums on the emulated CUDA device: CUB's signatures and
// two-phase temporary storage; in place (d_in == d_out) allowed as in CUB, any other overlap of
// input and output refused. Raw device pointers only; sums left to right in the input type.
#if defined(__CUDACC__)
#error "src/cuda/emu/include/cub is the emulated CUB, only for host C++ builds: it must not be on an nvcc include path"
#endif
#include <cuda_runtime.h>

#include <cstddef>
#include <iterator>
#include <type_traits>

#include "gridsph_emu/cub_common.hpp"

namespace cub {

struct DeviceScan {
  template <class InputIteratorT, class OutputIteratorT, class NumItemsT>
  static cudaError_t ExclusiveSum(void* d_temp_storage, size_t& temp_storage_bytes, InputIteratorT d_in,
                                  OutputIteratorT d_out, NumItemsT num_items, cudaStream_t stream = 0) {
    return scan<false>("cub::DeviceScan::ExclusiveSum", d_temp_storage, temp_storage_bytes, d_in, d_out, num_items,
                       stream);
  }
  template <class InputIteratorT, class OutputIteratorT, class NumItemsT>
  static cudaError_t InclusiveSum(void* d_temp_storage, size_t& temp_storage_bytes, InputIteratorT d_in,
                                  OutputIteratorT d_out, NumItemsT num_items, cudaStream_t stream = 0) {
    return scan<true>("cub::DeviceScan::InclusiveSum", d_temp_storage, temp_storage_bytes, d_in, d_out, num_items,
                      stream);
  }

 private:
  template <bool inclusive, class In, class Out, class N>
  static cudaError_t scan(const char* op, void* temp, size_t& temp_bytes, In in, Out out, N num_items,
                          cudaStream_t stream) {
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
    const bool in_place = static_cast<const void*>(in) == static_cast<const void*>(out);
    const d::Range ranges[] = {{"d_in", in, in_place ? 0 : n * sizeof(*in), false},
                               {"d_out", out, n * sizeof(*out), true},
                               {"d_temp_storage", temp, temp_bytes, true}};
    if (const cudaError_t e = d::check_ranges(op, ranges, 3); e != cudaSuccess) return e;

    d::DeviceAccess access(op, ranges, 3);
    using T = std::iter_value_t<In>;
    using Acc = std::decay_t<decltype(T{} + T{})>;  // as CUB's accumulator: chars add up in int
    Acc acc{};
    for (size_t i = 0; i < n; ++i) {
      const T x = in[i];  // read before the write: in place works
      if constexpr (inclusive) {
        acc = acc + x;
        out[i] = static_cast<std::iter_value_t<Out>>(acc);
      } else {
        out[i] = static_cast<std::iter_value_t<Out>>(acc);
        acc = acc + x;
      }
    }
    return cudaSuccess;
  }
};

}  // namespace cub
