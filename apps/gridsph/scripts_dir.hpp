#pragma once
// The Python scripts the program hands its figures to (scripts/plot_*.py), and the shell quoting
// of their command line.
#include <string>
#include <vector>

namespace gridsph::app {

// scripts/<name>: $GRIDSPH_SCRIPTS_DIR, ./scripts, then next to the executable (<exe>/../../scripts
// for a build folder inside the source tree, <exe dir>/../share/gridsph/scripts for an installed
// program), then $GRIDSPH_SOURCE_DIR/scripts. Empty if none exists; `tried` gets every path looked at.
std::string find_script(const std::string& name, std::vector<std::string>& tried);

// s in single quotes for /bin/sh.
std::string shell_quote(const std::string& s);

}  // namespace gridsph::app
