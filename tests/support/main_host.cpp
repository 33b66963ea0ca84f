// main() of gridsph_tests: the CPU backend, and the CUDA backend where a real device is present.
// Without one, the CUDA runs are not registered here at all (none would do anything but skip);
// gridsph_tests_emu runs them on the emulated device.
#include <gtest/gtest.h>

#include "cuda/cuda_solver.hpp"
#include "support/backends.hpp"

int main(int argc, char** argv) {
  gridsph::testing::test_backends() = {"cpu"};
  if (gridsph::cuda_device_available()) gridsph::testing::test_backends().push_back("cuda");
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
