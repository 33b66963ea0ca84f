#pragma once
// Shared helpers of the case reader: turning a toml++ node into the location and text that an
// InputError reports. Nodes that came from a --set override carry the source name kSetSource;
// they have no line in the case file, so their errors say "(from --set)" instead.
#include <string>

#include <toml++/toml.h>

#include "case/input_error.hpp"

namespace gridsph {

inline constexpr const char* kSetSource = "--set";

// s as a TOML basic string, quotes included ("a\"b"), so that it reads back as exactly s.
std::string toml_quote(const std::string& s);

struct TomlContext {
  std::string file;  // the case's source name, for every message

  static bool from_set(const toml::source_region& s) { return s.path && *s.path == kSetSource; }
  int line(const toml::source_region& s) const { return from_set(s) ? 0 : int(s.begin.line); }

  // The node as TOML text ("-1", "\"grid\"", "[0, 1]"); empty for a null node.
  static std::string text(const toml::node* n);

  // Throws an InputError located at node n (n may be null: then at `fallback`, e.g. the table
  // that lacks a required key).
  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& msg,
                         const toml::node* fallback = nullptr) const;
};

}  // namespace gridsph
