#include "case/builtin_cases.hpp"
#include "case/case_reader.hpp"
#include "commands.hpp"

namespace gridsph::app {

CaseConfig load_case(const std::string& path, const std::vector<std::string>& sets) {
  if (path.empty()) return read_case_string(default_case_toml(), "<builtin dam_break_2d>", sets);
  return read_case_file(path, sets);
}

}  // namespace gridsph::app
