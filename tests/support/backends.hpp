#pragma once
// Which backends a test program exercises, and the parameters of the tests that run for every
// backend x precision mode (x dimension). Two programs share the test sources:
//   gridsph_tests      cpu, and cuda when a real device is present (tests/support/main_host.cpp)
//   gridsph_tests_emu  cuda on the emulated device only (tests/support/main_emulated.cpp)
// Their main() fills test_backends() before the parameterised tests are instantiated, so a test
// suite parameterised with ValuesIn(backend_combos(...)) holds exactly what this program can run.
#include <gtest/gtest.h>

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace gridsph::testing {

std::vector<std::string>& test_backends();

// Non-null only in the emulated program: reseeds the emulated device's block and thread order.
extern void (*set_device_seed)(uint64_t seed);

struct Combo {
  std::string backend;  // "cpu" | "cuda"
  std::string mode;     // a precision mode
  int dim = 2;
};

// Every backend of this program x modes x dims.
std::vector<Combo> backend_combos(const std::vector<std::string>& modes, const std::vector<int>& dims = {2});
// Only the cuda backend, when this program runs it, x modes x dims (the CPU is the reference).
std::vector<Combo> cuda_combos(const std::vector<std::string>& modes, const std::vector<int>& dims = {2});
// Only the cpu backend, when this program runs it (the thread-count tests: a CPU property).
std::vector<Combo> cpu_combos(const std::vector<std::string>& modes, const std::vector<int>& dims = {2});
// "Cuda_gridf_2D": the backend capitalised (so `ctest -R Cuda` selects the CUDA runs).
std::string combo_name(const ::testing::TestParamInfo<Combo>& info);
std::string describe(const Combo& c);  // "cuda gridf 2D", for messages
inline void PrintTo(const Combo& c, std::ostream* os) { *os << describe(c); }

// Every precision mode of the policy list.
std::vector<std::string> all_modes();

}  // namespace gridsph::testing
