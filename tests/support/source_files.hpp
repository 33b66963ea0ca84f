#pragma once
// Where the tests find the repository's files (cases/*.toml, scripts/*.py). A test program that
// runs where it was built finds them at the source path compiled in; one carried to another machine
// (scripts/gpu_carry.sh: the bundle has cases/ beside the program, and the source tree is not
// there) must find them without it. In this order:
//   1. $GRIDSPH_SOURCE_DIR/<rel> when that variable is set (what ctest's Python tests get too);
//   2. <folder of the running program>/<rel> when that file exists (the carried bundle);
//   3. <the source folder compiled in>/<rel>.
#include <string>

namespace gridsph::testing {

// The path of the repository file <rel> ("cases/dam_break_3d.toml"), by the rules above. Returns
// the last candidate even when no file exists there, so a failing test names the path it tried.
std::string source_file(const std::string& rel);

}  // namespace gridsph::testing
