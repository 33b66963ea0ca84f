// main() of gridsph_tests_emu: the CUDA backend's own code on the emulated device
// (src/cuda/emu). Only the CUDA runs are registered (names containing "Cuda"); the device's block
// and thread order can be reseeded by the tests.
#include <gtest/gtest.h>

#include <gridsph_emu/emu.hpp>

#include "support/backends.hpp"

int main(int argc, char** argv) {
  gridsph::testing::test_backends() = {"cuda"};
  gridsph::testing::set_device_seed = [](uint64_t seed) { gridsph_emu::set_seed(seed); };
  ::testing::GTEST_FLAG(filter) = "*Cuda*";  // a --gtest_filter on the command line still wins
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
