#pragma once
// Stand-in for CUB's DeviceRadixSort on the emulated CUDA device: CUB's signatures and two-phase
// temporary-storage protocol (a null d_temp_storage asks for the bytes, a second call sorts),
// unsigned keys, any trivially copyable value. The result is CUB's: stable, ordered by the key
// bits [begin_bit, end_bit) only, inputs unchanged.
#if defined(__CUDACC__)
#error "src/cuda/emu/include/cub is the emulated CUB, only for host C++ builds: it must not be on an nvcc include path"
#endif
#include <cuda_runtime.h>

#include <cstddef>
#include <type_traits>

#include "gridsph_emu/cub_common.hpp"
#include "gridsph_emu/radix_sort.hpp"

namespace cub {

struct DeviceRadixSort {
  template <class KeyT, class ValueT, class NumItemsT>
  static cudaError_t SortPairs(void* d_temp_storage, size_t& temp_storage_bytes, const KeyT* d_keys_in,
                               KeyT* d_keys_out, const ValueT* d_values_in, ValueT* d_values_out, NumItemsT num_items,
                               int begin_bit = 0, int end_bit = int(sizeof(KeyT) * 8), cudaStream_t stream = 0) {
    static_assert(std::is_trivially_copyable_v<ValueT>, "SortPairs: values must be trivially copyable");
    return sort<true>("cub::DeviceRadixSort::SortPairs", d_temp_storage, temp_storage_bytes, d_keys_in, d_keys_out,
                      d_values_in, d_values_out, num_items, begin_bit, end_bit, stream);
  }

  template <class KeyT, class NumItemsT>
  static cudaError_t SortKeys(void* d_temp_storage, size_t& temp_storage_bytes, const KeyT* d_keys_in,
                              KeyT* d_keys_out, NumItemsT num_items, int begin_bit = 0,
                              int end_bit = int(sizeof(KeyT) * 8), cudaStream_t stream = 0) {
    return sort<false>("cub::DeviceRadixSort::SortKeys", d_temp_storage, temp_storage_bytes, d_keys_in, d_keys_out,
                       static_cast<const char*>(nullptr), static_cast<char*>(nullptr), num_items, begin_bit,
                       end_bit, stream);
  }

 private:
  template <bool with_values, class K, class V, class N>
  static cudaError_t sort(const char* op, void* temp, size_t& temp_bytes, const K* kin, K* kout, const V* vin,
                          V* vout, N num_items, int begin_bit, int end_bit, cudaStream_t stream) {
    static_assert(std::is_unsigned_v<K> && (sizeof(K) == 4 || sizeof(K) == 8),
                  "the gridsph emulated DeviceRadixSort sorts unsigned 32- and 64-bit keys");
    namespace d = gridsph_emu::detail;
    size_t n = 0;
    if (const cudaError_t e = d::item_count(op, num_items, n); e != cudaSuccess) return e;
    const size_t needed = d::radix_sort_temp_bytes<K, V>(n, with_values);
    if (temp == nullptr) {
      temp_bytes = needed;
      return cudaSuccess;
    }
    if (begin_bit < 0 || end_bit < begin_bit || end_bit > int(sizeof(K) * 8))
      return d::fail(cudaErrorInvalidValue, op, "bit range [%d, %d) is not inside the %d-bit key", begin_bit, end_bit,
                     int(sizeof(K) * 8));
    if (const cudaError_t e = d::check_stream(op, stream); e != cudaSuccess) return e;
    if (const cudaError_t e = d::check_temp(op, temp, temp_bytes, needed); e != cudaSuccess) return e;
    const d::Range ranges[] = {{"d_keys_in", kin, n * sizeof(K), false},
                               {"d_keys_out", kout, n * sizeof(K), true},
                               {"d_values_in", vin, with_values ? n * sizeof(V) : 0, false},
                               {"d_values_out", vout, with_values ? n * sizeof(V) : 0, true},
                               {"d_temp_storage", temp, temp_bytes, true}};
    if (const cudaError_t e = d::check_ranges(op, ranges, 5); e != cudaSuccess) return e;

    d::DeviceAccess access(op, ranges, 5);
    auto* base = static_cast<unsigned char*>(temp);
    base += (256 - reinterpret_cast<uintptr_t>(base) % 256) % 256;
    K* ktmp = reinterpret_cast<K*>(base);
    V* vtmp = reinterpret_cast<V*>(base + d::round_up_256(n * sizeof(K)));
    d::radix_sort<with_values>(kin, kout, vin, vout, ktmp, vtmp, n, begin_bit, end_bit);
    return cudaSuccess;
  }
};

}  // namespace cub
