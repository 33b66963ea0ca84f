#pragma once
// A case as the Python module holds it: the TOML text it came from, the keys set on it since
// (as "KEY=VALUE" items, the program's --set), and the CaseConfig they validate to. Every change
// re-reads the whole case through the case reader, so a key set from Python is checked exactly
// as `gridsph run --set` checks it, and a refused one leaves the case as it was.
#include <string>
#include <vector>

#include "model/case_config.hpp"

namespace gridsph::py {

struct CaseCore {
  std::string text;    // the TOML text
  std::string source;  // the file, or a name for text ("<string>", "<dict>"): in messages
  std::vector<std::string> sets;
  CaseConfig cfg;

  static CaseCore from_file(const std::string& path);
  static CaseCore from_text(const std::string& text, const std::string& source);
  // "KEY=VALUE" (VALUE as TOML); throws InputError and changes nothing when refused.
  void set(const std::string& item);
  // The config with extra items applied, the case itself unchanged (Simulation's options).
  CaseConfig with(const std::vector<std::string>& extra) const;
};

}  // namespace gridsph::py
