#include "case/builtin_cases.hpp"
#include "case/case_reader.hpp"
#include "commands.hpp"

namespace gridsph::app {

CaseLoader case_loader(const std::string& path, const std::vector<std::string>& sets) {
  if (path.empty()) return case_text_loader(default_case_toml(), "<builtin dam_break_2d>", sets);
  return case_file_loader(path, sets);
}

CaseConfig load_case(const std::string& path, const std::vector<std::string>& sets) {
  return case_loader(path, sets)({});
}

}  // namespace gridsph::app
