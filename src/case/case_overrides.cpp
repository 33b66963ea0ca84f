#include "case/case_overrides.hpp"

#include <algorithm>
#include <cctype>

#include "case/case_schema.hpp"

namespace gridsph {

namespace {

struct PathPart {
  std::string name;
  int index = -1;  // [N] when >= 0
};

std::string trim(std::string s) {
  auto sp = [](unsigned char c) { return std::isspace(c) != 0; };
  s.erase(s.begin(), std::find_if_not(s.begin(), s.end(), sp));
  s.erase(std::find_if_not(s.rbegin(), s.rend(), sp).base(), s.end());
  return s;
}

// Parses VALUE as TOML; a VALUE that is not TOML becomes a string. The node's source says
// "--set" either way, so later errors about it are reported as coming from the command line.
toml::table parse_value(const std::string& value) {
  try {
    toml::table t = toml::parse("v = " + value, std::string_view(kSetSource));
    if (t.size() == 1 && t.contains("v")) return t;
  } catch (const toml::parse_error&) {
  }
  return toml::parse("v = " + toml_quote(value), std::string_view(kSetSource));
}

}  // namespace

void apply_overrides(toml::table& root, const std::vector<std::string>& sets, const TomlContext& ctx) {
  for (const std::string& item : sets) {
    size_t eq = item.find('=');
    std::string key = trim(item.substr(0, eq));
    std::string value = eq == std::string::npos ? std::string() : trim(item.substr(eq + 1));
    auto bad = [&](const std::string& why) -> void {
      throw InputError(ctx.file, 0, key, value, "--set: " + why);
    };
    if (eq == std::string::npos || key.empty()) bad("expected KEY=VALUE, got '" + item + "'");

    // Split "a.b[2].c" into parts with optional indices.
    std::vector<PathPart> parts;
    size_t pos = 0;
    while (pos <= key.size()) {
      size_t dot = key.find('.', pos);
      std::string p = key.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
      PathPart part;
      size_t br = p.find('[');
      if (br != std::string::npos) {
        if (p.back() != ']' || br + 2 > p.size() - 1) bad("malformed index in key");
        std::string idx = p.substr(br + 1, p.size() - br - 2);
        if (!std::all_of(idx.begin(), idx.end(), [](unsigned char c) { return std::isdigit(c); }))
          bad("malformed index in key");
        part.index = std::stoi(idx);
        p = p.substr(0, br);
      }
      part.name = p;
      parts.push_back(part);
      if (dot == std::string::npos) break;
      pos = dot + 1;
    }

    // Walk the schema and the table together: sections (possibly arrays), then the final key.
    toml::table* tbl = &root;
    std::string sec_name;
    const SchemaSection* sec = nullptr;
    for (size_t i = 0; i + 1 < parts.size(); ++i) {
      const PathPart& p = parts[i];
      std::string name = sec_name.empty() ? p.name : sec_name + "." + p.name;
      const SchemaSection* next = find_section(name);
      if (!next || (i == 0 && name.find('.') != std::string::npos)) {
        std::vector<std::string> cands;
        for (const auto& s : case_schema()) cands.push_back(s.name);
        std::string near = closest_word(name, cands);
        bad("unknown section '" + name + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?"));
      }
      if (next->array) {
        if (p.index < 0) bad("'" + name + "' is an array of tables; write " + p.name + "[N]");
        toml::array* arr = (*tbl)[p.name].as_array();
        if (!arr || size_t(p.index) >= arr->size() || !(*arr)[size_t(p.index)].is_table())
          bad("the case has no [[" + name + "]] number " + std::to_string(p.index) + " (counted from 0)");
        tbl = (*arr)[size_t(p.index)].as_table();
      } else {
        if (p.index >= 0) bad("'" + name + "' is not an array");
        if (!tbl->contains(p.name)) tbl->insert(p.name, toml::table{});
        tbl = (*tbl)[p.name].as_table();
        if (!tbl) bad("'" + name + "' is not a section");
      }
      sec_name = name, sec = next;
    }
    const PathPart& last = parts.back();
    std::vector<std::string> keys;
    if (sec)
      for (const char* k : sec->keys)
        if (!find_section(sec_name + "." + k)) keys.push_back(k);
    if (!sec || last.index >= 0 || std::find(keys.begin(), keys.end(), last.name) == keys.end()) {
      std::string near = sec ? closest_word(last.name, keys) : std::string();
      bad("unknown key" + (near.empty() ? "" : "; did you mean '" + sec_name + "." + near + "'?"));
    }
    toml::table parsed = parse_value(value);
    tbl->insert_or_assign(last.name, std::move(*parsed.get("v")));
  }
}

}  // namespace gridsph
