#pragma once
// The names of the precision modes, from the one policy list (core/policy_list.hpp), for
// everything that accepts or prints them: the case reader, compare, bench, the factories.
// Header-only so that the CUDA library, which does not link the host library, shares it.
#include <string>
#include <string_view>
#include <vector>

#include "core/policy_list.hpp"

namespace gridsph {

// {"double", "single", "grid", "gridf"}: the list's order.
inline const std::vector<std::string>& precision_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
#define GRIDSPH_NAME_OF(P) v.emplace_back(P::name);
    GRIDSPH_FOR_EACH_POLICY(GRIDSPH_NAME_OF)
#undef GRIDSPH_NAME_OF
    return v;
  }();
  return names;
}

inline bool is_precision_name(std::string_view s) {
  for (const auto& n : precision_names())
    if (n == s) return true;
  return false;
}

// The names joined, for messages: "double, single, grid, gridf", or with quotes and "or"
// (quoted = true): "\"double\", \"single\", \"grid\" or \"gridf\"".
inline std::string precision_names_text(bool quoted = false) {
  const auto& v = precision_names();
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) s += quoted && i + 1 == v.size() ? " or " : ", ";
    s += quoted ? "\"" + v[i] + "\"" : v[i];
  }
  return s;
}

}  // namespace gridsph
