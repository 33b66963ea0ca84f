#pragma once
// Shared by the emulated CUB algorithms: argument checks common to all of them.
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "gridsph_emu/checks.hpp"

namespace gridsph_emu::detail {

// Fixed temporary storage of the algorithms that need none here (reduce, scan, select); they
// still ask for some, so a caller that skips the first call is caught as with the real CUB.
constexpr size_t kSmallTempBytes = 256;

template <class It>
constexpr void require_pointer() {
  static_assert(std::is_pointer_v<It>,
                "the gridsph emulated CUB takes raw device pointers only (no fancy iterators)");
}

// num_items as a size, or an error for a negative count.
template <class N>
cudaError_t item_count(const char* op, N num_items, size_t& n) {
  static_assert(std::is_integral_v<N>, "num_items must be an integer");
  if constexpr (std::is_signed_v<N>) {
    if (num_items < 0) return fail(cudaErrorInvalidValue, op, "num_items = %lld is negative", (long long)num_items);
  }
  n = size_t(num_items);
  return cudaSuccess;
}

}  // namespace gridsph_emu::detail
