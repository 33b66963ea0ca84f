#pragma once
// The DualSPHysics reference layouts of the benchmark comparison (docs/performance.md), as case
// text, so that they are read and validated like any case file (and take --set overrides):
//   "dsph2d": 1 m x 2 m water column in a 4 m x 3 m open tank, one boundary layer, dp = 0.01 m,
//             h = 1.414 dp: 20,000 fluid + 1,002 boundary = 21,002 particles (DualSPHysics: 21,001).
//   "dsph3d": 1 x 1 x 2 m column in a 4 x 1 x 3 m open tank, one boundary layer, dp = 0.0255 m,
//             h = 1.414 dp: 118,638 fluid + 53,247 boundary = 171,885 particles (DualSPHysics 3D
//             dam break: 171,496).
// Physics, time and run settings are the built-in dam break's (the reader's defaults).
#include <string>
#include <vector>

#include "model/case_config.hpp"

namespace gridsph {

// The case text of a reference layout. Throws std::invalid_argument for another name.
std::string reference_case_toml(const std::string& name);
// Read and validated, with overrides "KEY=VALUE".
CaseConfig reference_case(const std::string& name, const std::vector<std::string>& sets = {});
const char* reference_names();  // "dsph2d, dsph3d"

}  // namespace gridsph
