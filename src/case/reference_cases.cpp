#include "case/reference_cases.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "case/case_reader.hpp"

namespace gridsph {

namespace {

// DualSPHysics: h = coefh sqrt(dim) dp with coefh = 1 in 2D, kept at the 2D value in 3D so both
// references share h/dp; one layer of boundary particles as in its dam breaks.
constexpr const char* kDsph2d = R"(# DualSPHysics' 2D dam break layout (reference of the benchmark)
[case]
name = "reference_dsph2d"
dimension = 2
[domain]
min = [-0.1, -0.1]
max = [4.1, 4.0]
[resolution]
dx = 0.01
h_factor = 1.414
[[fluid]]
min = [0.0, 0.0]
max = [1.0, 2.0]
[tank]
min = [0.0, 0.0]
max = [4.0, 3.0]
layers = 1
open_top = true
[time]
t_end = 0.45
output_interval = 0.005
frame_every = 4
)";

constexpr const char* kDsph3d = R"(# DualSPHysics' 3D dam break layout (reference of the benchmark)
[case]
name = "reference_dsph3d"
dimension = 3
[domain]
min = [-0.1, -0.1, -0.1]
max = [4.1, 1.1, 4.0]
[resolution]
dx = 0.0255
h_factor = 1.414
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [1.0, 1.0, 2.0]
[tank]
min = [0.0, 0.0, 0.0]
max = [4.0, 1.0, 3.0]
layers = 1
open_top = true
[time]
t_end = 0.45
output_interval = 0.005
frame_every = 4
)";

}  // namespace

const char* reference_names() { return "dsph2d, dsph3d"; }

std::string reference_case_toml(const std::string& name) {
  if (name == "dsph2d") return kDsph2d;
  if (name == "dsph3d") return kDsph3d;
  throw std::invalid_argument(fmt::format("unknown reference '{}' (expected one of {})", name, reference_names()));
}

CaseConfig reference_case(const std::string& name, const std::vector<std::string>& sets) {
  return read_case_string(reference_case_toml(name), "<reference " + name + ">", sets);
}

}  // namespace gridsph
