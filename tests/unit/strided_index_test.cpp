// The per-item offsets of the CUDA backend's frame staging (core/strided_index.hpp) past 2^31:
// the counts where the int products 3 * i and 4 * i used to wrap. The same inline function is
// what the kernels of cuda/device_frames.cuh compute with, on the device and on the emulated one;
// a frame of that many particles (tens of GB) is too large to stage in a test, the offset is not.
#include <gtest/gtest.h>

#include <climits>
#include <cstdint>
#include <type_traits>

#include "core/strided_index.hpp"

namespace gridsph {
namespace {

TEST(StridedIndex, IsSixtyFourBitPastTheIntRange) {
  static_assert(std::is_same_v<decltype(strided(0, 4)), size_t> && sizeof(size_t) == 8);
  // 5.4e8 vertices of 4 floats: the first count at which 4 * i no longer fits in an int.
  const int i4 = INT_MAX / 4 + 1;
  EXPECT_EQ(strided(i4, 4), uint64_t(i4) * 4);
  EXPECT_GT(strided(i4, 4), uint64_t(INT_MAX));
  // 7.2e8 staged positions of 3 doubles.
  const int i3 = INT_MAX / 3 + 1;
  EXPECT_EQ(strided(i3, 3), uint64_t(i3) * 3);
  // The largest particle index.
  EXPECT_EQ(strided(INT_MAX, 4), uint64_t(INT_MAX) * 4);
  EXPECT_EQ(strided(INT_MAX, 3) + 2, uint64_t(INT_MAX) * 3 + 2);
  EXPECT_EQ(strided(0, 3), 0u);
}

}  // namespace
}  // namespace gridsph
