#include "case/case_schema.hpp"

#include <algorithm>

#include "case/scheme_keys.hpp"

namespace gridsph {

const std::vector<SchemaSection>& case_schema() {
  static const std::vector<SchemaSection> s = {
      {"case", false, {"name", "dimension", "origin"}},
      {"domain", false, {"min", "max", "periodic"}},
      {"resolution", false, {"dx", "h_factor"}},
      {"fluid", true, {"min", "max"}},
      {"tank", false, {"min", "max", "layers", "open_top"}},
      {"wall", true, {"min", "max"}},
      {"geometry", true, {"name", "file", "role", "scale", "rotate", "translate", "layers"}},
      {"physics", false, {"rho0", "gravity", "c0_factor", "c0", "h_max", "gamma", "alpha", "beta",
                          "phi_factor", "clamp_negative_pressure", "background_pressure", "wall_viscosity", "wall_D", "wall_r0_factor",
                          "rho_min", "rho_max"}},
      {"scheme", false, scheme_key_table().schema_keys()},  // from its descriptor (case/scheme_keys.cpp)
      {"time", false, {"t_end", "courant", "dt", "output_interval", "frame_every", "checkpoint_interval"}},
      {"run", false, {"precision", "backend", "threads", "max_lost_fraction"}},
      {"output", false, {"format", "fields", "position", "compression"}},
      {"gauges", false, {"a", "front_min_neighbours", "column_band", "column_wall_x", "probe"}},
      {"gauges.probe", true, {"name", "position"}},
      {"measure", false, {"point", "elevation", "flow", "force"}},
      {"measure.point", true, {"name", "every", "every_steps", "reference", "reference_columns", "at", "from", "to",
                               "n", "dry_threshold", "face", "face_size", "face_normal"}},
      {"measure.elevation", true, {"name", "every", "every_steps", "reference", "reference_columns", "at",
                                   "threshold", "from", "to"}},
      {"measure.flow", true, {"name", "every", "every_steps", "reference", "reference_columns", "centre", "normal",
                              "size", "radius", "thickness"}},
      {"measure.force", true, {"name", "every", "every_steps", "reference", "reference_columns", "min", "max",
                               "about", "geometry"}},
  };
  return s;
}

const SchemaSection* find_section(std::string_view name) {
  for (const auto& s : case_schema())
    if (name == s.name) return &s;
  return nullptr;
}

int edit_distance(std::string_view a, std::string_view b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = int(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = int(i);
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1] ? 1 : 0)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closest_word(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  int best_d = 3;
  for (const auto& c : candidates) {
    int d = edit_distance(word, c);
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}

namespace {

std::string unknown_message(const std::string& what, std::string_view word,
                            const std::vector<std::string>& candidates, const std::string& prefix) {
  std::string m = "unknown " + what;
  std::string near = closest_word(word, candidates);
  if (!near.empty()) m += "; did you mean '" + prefix + near + "'?";
  return m;
}

// Checks one table against its section's keys; sub-sections (gauges.probe) recurse.
void check_table(const toml::table& t, const SchemaSection& sec, const std::string& shown,
                 const TomlContext& ctx) {
  std::vector<std::string> keys(sec.keys.begin(), sec.keys.end());
  for (auto&& [k, v] : t) {
    std::string key(k.str());
    std::string dotted = shown + "." + key;
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      std::string m = unknown_message("key", key, keys, shown + ".");
      std::string value = v.is_table() ? std::string() : TomlContext::text(&v);
      throw InputError(ctx.file, ctx.line(k.source()), dotted, value, m);
    }
    std::string sub_name = std::string(sec.name) + "." + key;
    if (const SchemaSection* sub = find_section(sub_name)) {
      const toml::array* arr = v.as_array();
      if (!arr || !arr->is_array_of_tables())
        ctx.fail(&v, dotted, "must be an array of tables ([[" + sub_name + "]])");
      for (size_t i = 0; i < arr->size(); ++i)
        check_table(*(*arr)[i].as_table(), *sub, dotted + "[" + std::to_string(i) + "]", ctx);
    }
  }
}

}  // namespace

void check_unknown_keys(const toml::table& root, const TomlContext& ctx) {
  std::vector<std::string> top;
  for (const auto& s : case_schema())
    if (std::string_view(s.name).find('.') == std::string_view::npos) top.push_back(s.name);
  for (auto&& [k, v] : root) {
    std::string name(k.str());
    const SchemaSection* sec = find_section(name);
    if (!sec || std::string_view(sec->name).find('.') != std::string_view::npos) {
      std::string m = unknown_message("section [" + name + "]", name, top, "");
      throw InputError(ctx.file, ctx.line(k.source()), name, "", m);
    }
    if (sec->array) {
      const toml::array* arr = v.as_array();
      if (!arr || !arr->is_array_of_tables())
        ctx.fail(&v, name, "must be an array of tables ([[" + name + "]] sections)");
      for (size_t i = 0; i < arr->size(); ++i)
        check_table(*(*arr)[i].as_table(), *sec, name + "[" + std::to_string(i) + "]", ctx);
    } else {
      const toml::table* t = v.as_table();
      if (!t) ctx.fail(&v, name, "must be a section [" + name + "]");
      check_table(*t, *sec, name, ctx);
    }
  }
}

}  // namespace gridsph
