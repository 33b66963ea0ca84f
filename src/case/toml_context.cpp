#include "case/toml_context.hpp"

#include <cstdio>
#include <sstream>

#include <fmt/format.h>

namespace gridsph {

std::string toml_quote(const std::string& s) {
  std::string q = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      q += '\\';
      q += char(c);
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04X", unsigned(c));
      q += buf;
    } else {
      q += char(c);
    }
  }
  return q + "\"";
}

std::string TomlContext::text(const toml::node* n) {
  // Numbers in shortest round-trip form ("0.3", not toml++'s "0.29999999999999999"), so the
  // message shows the value the way the user wrote it.
  if (!n) return {};
  if (const auto* f = n->as_floating_point()) {
    std::string s = fmt::format("{}", f->get());
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it recognisably a float
    return s;
  }
  if (const auto* i = n->as_integer()) return fmt::format("{}", i->get());
  if (const auto* b = n->as_boolean()) return b->get() ? "true" : "false";
  if (const auto* s = n->as_string()) return toml_quote(s->get());
  if (const auto* a = n->as_array()) {
    std::string s = "[";
    for (size_t k = 0; k < a->size(); ++k) s += (k ? ", " : "") + text(&(*a)[k]);
    return s + "]";
  }
  if (n->is_table()) return "{...}";
  std::ostringstream os;  // dates and times
  n->visit([&](auto&& v) { os << v; });
  return os.str();
}

void TomlContext::fail(const toml::node* n, const std::string& key, const std::string& msg,
                       const toml::node* fallback) const {
  const toml::node* at = n ? n : fallback;
  int ln = at ? line(at->source()) : 0;
  std::string m = msg;
  if (at && from_set(at->source())) m += " (from --set)";
  throw InputError(file, ln, key, n ? text(n) : std::string(), m);
}

}  // namespace gridsph
