#pragma once
// Stand-in for CUB's DeviceSelect::Flagged on the emulated CUDA device: copies the items whose
// flag is nonzero, in order, and writes their count to *d_num_selected_out (device memory).
// CUB's signature and two-phase temporary storage; raw device pointers only.
#if defined(__CUDACC__)
#error "src/cuda/emu/include/cub is the emulated CUB, only for host C++ builds: it must not be on an nvcc include path"
#endif
#include <cuda_runtime.h>

#include <cstddef>
#include <iterator>

#include "gridsph_emu/cub_common.hpp"

namespace cub {

struct DeviceSelect {
  template <class InputIteratorT, class FlagIterator, class OutputIteratorT, class NumSelectedIteratorT,
            class NumItemsT>
  static cudaError_t Flagged(void* d_temp_storage, size_t& temp_storage_bytes, InputIteratorT d_in,
                             FlagIterator d_flags, OutputIteratorT d_out, NumSelectedIteratorT d_num_selected_out,
                             NumItemsT num_items, cudaStream_t stream = 0) {
    namespace d = gridsph_emu::detail;
    const char* op = "cub::DeviceSelect::Flagged";
    d::require_pointer<InputIteratorT>();
    d::require_pointer<FlagIterator>();
    d::require_pointer<OutputIteratorT>();
    d::require_pointer<NumSelectedIteratorT>();
    size_t n = 0;
    if (const cudaError_t e = d::item_count(op, num_items, n); e != cudaSuccess) return e;
    if (d_temp_storage == nullptr) {
      temp_storage_bytes = d::kSmallTempBytes;
      return cudaSuccess;
    }
    if (const cudaError_t e = d::check_stream(op, stream); e != cudaSuccess) return e;
    if (const cudaError_t e = d::check_temp(op, d_temp_storage, temp_storage_bytes, d::kSmallTempBytes);
        e != cudaSuccess)
      return e;
    const d::Range ranges[] = {{"d_in", d_in, n * sizeof(*d_in), false},
                               {"d_flags", d_flags, n * sizeof(*d_flags), false},
                               {"d_num_selected_out", d_num_selected_out, sizeof(*d_num_selected_out), true},
                               {"d_temp_storage", d_temp_storage, temp_storage_bytes, true}};
    if (const cudaError_t e = d::check_ranges(op, ranges, 4); e != cudaSuccess) return e;

    d::DeviceAccess access(op, ranges, 4);
    size_t count = 0;
    for (size_t i = 0; i < n; ++i)
      if (d_flags[i]) ++count;
    // The output's extent is the number selected: checked once it is known, before any write.
    const d::Range all[] = {ranges[0], ranges[1], ranges[2], ranges[3], {"d_out", d_out, count * sizeof(*d_out), true}};
    if (const cudaError_t e = d::check_ranges(op, all, 5); e != cudaSuccess) return e;
    size_t k = 0;
    for (size_t i = 0; i < n; ++i)
      if (d_flags[i]) d_out[k++] = d_in[i];
    *d_num_selected_out = static_cast<std::iter_value_t<NumSelectedIteratorT>>(count);
    return cudaSuccess;
  }
};

}  // namespace cub
