#pragma once
// The set of sections and keys a case file may contain. One table serves both the check for
// unknown keys in a file (typos must not pass silently as defaults) and the check of --set keys.
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "case/toml_context.hpp"

namespace gridsph {

struct SchemaSection {
  const char* name;    // dotted: "physics", "gauges.probe"
  bool array;          // an array of tables ([[fluid]])
  std::vector<const char*> keys;
};

const std::vector<SchemaSection>& case_schema();
const SchemaSection* find_section(std::string_view dotted_name);

// Levenshtein distance, for "did you mean" suggestions.
int edit_distance(std::string_view a, std::string_view b);
// The candidate closest to `word` if within edit distance 2, else "".
std::string closest_word(std::string_view word, const std::vector<std::string>& candidates);

// Throws an InputError for the first key or section of `root` that the schema does not know.
void check_unknown_keys(const toml::table& root, const TomlContext& ctx);

}  // namespace gridsph
