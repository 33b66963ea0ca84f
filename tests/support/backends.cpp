#include "support/backends.hpp"

#include <cctype>

#include "model/precision_names.hpp"

namespace gridsph::testing {

std::vector<std::string>& test_backends() {
  static std::vector<std::string> backends{"cpu"};
  return backends;
}

void (*set_device_seed)(uint64_t) = nullptr;

std::vector<std::string> all_modes() { return precision_names(); }

namespace {
std::vector<Combo> combos_of(const std::vector<std::string>& backends, const std::vector<std::string>& modes,
                             const std::vector<int>& dims) {
  std::vector<Combo> out;
  for (const auto& b : backends)
    for (int d : dims)
      for (const auto& m : modes) out.push_back(Combo{b, m, d});
  return out;
}
}  // namespace

std::vector<Combo> backend_combos(const std::vector<std::string>& modes, const std::vector<int>& dims) {
  return combos_of(test_backends(), modes, dims);
}

std::vector<Combo> cuda_combos(const std::vector<std::string>& modes, const std::vector<int>& dims) {
  std::vector<std::string> cuda;
  for (const auto& b : test_backends())
    if (b == "cuda") cuda.push_back(b);
  return combos_of(cuda, modes, dims);
}

std::vector<Combo> cpu_combos(const std::vector<std::string>& modes, const std::vector<int>& dims) {
  std::vector<std::string> cpu;
  for (const auto& b : test_backends())
    if (b == "cpu") cpu.push_back(b);
  return combos_of(cpu, modes, dims);
}

std::string combo_name(const ::testing::TestParamInfo<Combo>& info) {
  std::string b = info.param.backend;
  if (!b.empty()) b[0] = char(std::toupper(static_cast<unsigned char>(b[0])));
  return b + "_" + info.param.mode + "_" + std::to_string(info.param.dim) + "D";
}

std::string describe(const Combo& c) { return c.backend + " " + c.mode + " " + std::to_string(c.dim) + "D"; }

}  // namespace gridsph::testing
