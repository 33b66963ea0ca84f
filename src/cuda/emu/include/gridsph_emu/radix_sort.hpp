#pragma once
// The host algorithm behind the emulated cub::DeviceRadixSort: a stable LSD radix sort that looks
// at exactly the key bits [begin_bit, end_bit), 8 bits per pass, as CUB's result is defined.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace gridsph_emu::detail {

constexpr size_t round_up_256(size_t b) { return (b + 255) / 256 * 256; }

// Temporary storage the sort asks for: the alternate key (and value) buffers, plus room to align
// the start of `d_temp_storage` to 256 bytes.
template <class K, class V>
constexpr size_t radix_sort_temp_bytes(size_t n, bool with_values) {
  return 256 + round_up_256(n * sizeof(K)) + (with_values ? round_up_256(n * sizeof(V)) : 0);
}

// Sorts (kin, vin) into (kout, vout); ktmp/vtmp are n-element scratch arrays. The input is left
// unchanged. vin/vout/vtmp are ignored without values (SortKeys).
template <bool with_values, class K, class V>
void radix_sort(const K* kin, K* kout, const V* vin, V* vout, K* ktmp, V* vtmp, size_t n, int begin_bit,
                int end_bit) {
  static_assert(std::is_unsigned_v<K>, "radix_sort: unsigned keys only");
  const int passes = (end_bit - begin_bit + 7) / 8;
  if (passes == 0) {
    if (n > 0) std::memcpy(kout, kin, n * sizeof(K));
    if constexpr (with_values)
      if (n > 0) std::memcpy(vout, vin, n * sizeof(V));
    return;
  }
  const K* ks = kin;
  const V* vs = vin;
  for (int p = 0; p < passes; ++p) {
    // The last pass must land in the output: count back from it, alternating with the scratch.
    const bool to_out = (passes - 1 - p) % 2 == 0;
    K* kd = to_out ? kout : ktmp;
    V* vd = to_out ? vout : vtmp;
    const int shift = begin_bit + 8 * p;
    const int bits = end_bit - shift < 8 ? end_bit - shift : 8;
    const K mask = K((1u << bits) - 1u);
    size_t start[257] = {};
    for (size_t i = 0; i < n; ++i) ++start[size_t((ks[i] >> shift) & mask) + 1];
    for (int d = 0; d < 256; ++d) start[d + 1] += start[d];
    for (size_t i = 0; i < n; ++i) {  // in input order: stable
      const size_t j = start[size_t((ks[i] >> shift) & mask)]++;
      kd[j] = ks[i];
      if constexpr (with_values) vd[j] = vs[i];
    }
    ks = kd;
    vs = vd;
  }
}

}  // namespace gridsph_emu::detail
