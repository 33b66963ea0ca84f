#pragma once
// A case-file table described once: per key its name, kind, allowed values, default per preset,
// range and doc text, and how it is stored in the table's spec struct. From the one descriptor
// come the schema's key list (case_schema.cpp), the reader, the writer (the resolved table in a
// run's case.toml, which --resume reads) and the README's markdown table, so none can drift from
// the others. Only [scheme] is described this way so far (case/scheme_keys.cpp); another section
// moves over by giving its own KeyTable<ItsSpec>.
//
// Values travel as double: a choice as the index of its name (= the enum's value), an integer
// exactly (|v| < 2^53). Defaults are written as the case file would write them, without quotes
// ("cubic", "0.1", "40"), one per preset in the table's preset order (or one for all).
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "case/case_schema.hpp"
#include "case/toml_context.hpp"

namespace gridsph {

enum class KeyKind { choice, number, integer };

// lo < v (lo_open) or lo <= v, and v <= hi.
struct KeyRange {
  double lo = -std::numeric_limits<double>::infinity();
  bool lo_open = false;
  double hi = std::numeric_limits<double>::infinity();

  bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && v <= hi; }
  // "in (0, 1]", "> 0", ">= 1"; empty without bounds.
  std::string text() const {
    const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
    if (has_lo && has_hi) return fmt::format("in {}{}, {}]", lo_open ? "(" : "[", lo, hi);
    if (has_lo) return fmt::format("{} {}", lo_open ? ">" : ">=", lo);
    if (has_hi) return fmt::format("<= {}", hi);
    return {};
  }
};

template <class Spec>
struct KeyDesc {
  const char* name;
  KeyKind kind;
  std::vector<std::string> choices;   // choice: the allowed names; index = the stored value
  std::vector<std::string> defaults;  // per preset (or one for all), as the file writes them unquoted
  KeyRange range;                     // number, integer
  const char* doc;                    // for the README table (markdown)
  double (*get)(const Spec&);
  void (*set)(Spec&, double);
};

template <class Spec>
struct KeyTable {
  const char* section;               // "scheme"
  std::vector<std::string> presets;  // empty: no preset key; else a key "preset" selecting a defaults column
  const char* preset_doc;
  std::string Spec::*preset_member;  // where the preset's name is stored (with presets)
  std::vector<KeyDesc<Spec>> keys;

  const std::string& default_of(const KeyDesc<Spec>& k, size_t preset) const {
    return k.defaults.size() == 1 ? k.defaults[0] : k.defaults.at(preset);
  }
  size_t preset_index(const std::string& name) const {
    for (size_t i = 0; i < presets.size(); ++i)
      if (presets[i] == name) return i;
    return presets.size();
  }
  // The value a default text stands for.
  double parse_default(const KeyDesc<Spec>& k, const std::string& text) const {
    if (k.kind == KeyKind::choice) {
      for (size_t i = 0; i < k.choices.size(); ++i)
        if (k.choices[i] == text) return double(i);
      throw std::logic_error(std::string("key table: bad default ") + text + " of " + section + "." + k.name);
    }
    return std::stod(text);
  }

  // The spec of a preset (index into presets; 0 without presets): every key at its default.
  Spec preset_spec(size_t preset) const {
    Spec s{};
    if (!presets.empty()) s.*preset_member = presets.at(preset);
    for (const auto& k : keys) k.set(s, parse_default(k, default_of(k, preset)));
    return s;
  }

  // The schema's key list of the section.
  std::vector<const char*> schema_keys() const {
    std::vector<const char*> v;
    if (!presets.empty()) v.push_back("preset");
    for (const auto& k : keys) v.push_back(k.name);
    return v;
  }

  // The value of one key as TOML text.
  std::string value_text(const KeyDesc<Spec>& k, const Spec& s) const {
    const double v = k.get(s);
    if (k.kind == KeyKind::choice) return toml_quote(k.choices.at(size_t(v)));
    if (k.kind == KeyKind::integer) return fmt::format("{}", int64_t(v));
    return fmt::format("{}", v);  // shortest round-trip text, valid TOML
  }

  // "\n[section]\npreset = ...\nkey = value\n..." with every key explicit.
  std::string write(const Spec& s) const {
    std::string out = fmt::format("\n[{}]\n", section);
    if (!presets.empty()) out += "preset = " + toml_quote(s.*preset_member) + "\n";
    for (const auto& k : keys) out += fmt::format("{} = {}\n", k.name, value_text(k, s));
    return out;
  }

  // Reads the section `t` (null: absent): the preset first, then every key written explicitly
  // overrides it. Errors are InputErrors at the offending value (key "section.key").
  Spec read(const toml::table* t, const TomlContext& ctx) const {
    size_t preset = 0;
    const std::string sec = section;
    if (!presets.empty() && t) {
      if (const toml::node* n = t->get("preset")) {
        if (!n->is_string()) ctx.fail(n, sec + ".preset", "must be a string: " + names_text(presets));
        preset = preset_index(n->as_string()->get());
        if (preset == presets.size())
          ctx.fail(n, sec + ".preset", unknown_value(n->as_string()->get(), presets));
      }
    }
    Spec s = preset_spec(preset);
    if (!t) return s;
    for (const auto& k : keys) {
      const toml::node* n = t->get(k.name);
      if (!n) continue;
      const std::string key = sec + "." + k.name;
      double v = 0;
      if (k.kind == KeyKind::choice) {
        if (!n->is_string()) ctx.fail(n, key, "must be a string: " + names_text(k.choices));
        const std::string name = n->as_string()->get();
        size_t i = 0;
        while (i < k.choices.size() && k.choices[i] != name) ++i;
        if (i == k.choices.size()) ctx.fail(n, key, unknown_value(name, k.choices));
        v = double(i);
      } else if (k.kind == KeyKind::integer) {
        if (!n->is_integer()) ctx.fail(n, key, "must be an integer " + k.range.text());
        const int64_t iv = n->as_integer()->get();
        if (iv < -1000000000 || iv > 1000000000) ctx.fail(n, key, "is out of range");
        v = double(iv);
      } else {
        if (n->is_integer())
          v = double(n->as_integer()->get());
        else if (n->is_floating_point())
          v = n->as_floating_point()->get();
        else
          ctx.fail(n, key, "must be a number " + k.range.text());
        if (!std::isfinite(v)) ctx.fail(n, key, "must be a finite number");
      }
      if (k.kind != KeyKind::choice && !k.range.contains(v)) ctx.fail(n, key, "must be " + k.range.text());
      k.set(s, v);
    }
    return s;
  }

  // The README's table of the section: one row per key, a column of defaults per preset.
  // (Plain appends: GCC 12 warns falsely (-Wrestrict) about chains of std::string operator+.)
  std::string markdown() const {
    auto code = [](const std::string& x) { return std::string("`").append(x).append("`"); };
    auto quote = [](const std::string& x) { return std::string("\"").append(x).append("\""); };
    std::string out;
    auto cell = [&](const std::string& x) { out.append(" ").append(x).append(" |"); };
    const std::string sec = section;
    const size_t ncol = presets.empty() ? 1 : presets.size();
    out.append("|");
    cell(sec + ".key");
    if (presets.empty())
      cell("default");
    else
      for (const auto& p : presets) cell(p);
    cell("values");
    cell("meaning");
    out.append("\n|---|");
    for (size_t i = 0; i < ncol; ++i) out.append("---|");
    out.append("---|---|\n");
    if (!presets.empty()) {
      out.append("|");
      cell(code(sec + ".preset"));
      for (size_t i = 0; i < ncol; ++i) cell(code(quote(presets[i])));
      cell(choices_text(presets, code));
      cell(preset_doc);
      out.append("\n");
    }
    for (const auto& k : keys) {
      out.append("|");
      cell(code(sec + "." + k.name));
      for (size_t i = 0; i < ncol; ++i) {
        const std::string& d = default_of(k, i);
        cell(code(k.kind == KeyKind::choice ? quote(d) : d));
      }
      std::string values;
      if (k.kind == KeyKind::choice)
        values = choices_text(k.choices, code);
      else
        values.append(k.kind == KeyKind::integer ? "integer " : "").append(k.range.text());
      cell(values);
      cell(k.doc);
      out.append("\n");
    }
    return out;
  }

 private:
  static std::string names_text(const std::vector<std::string>& names) {
    std::string s;
    for (size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + toml_quote(names[i]);
    return s;
  }
  template <class Code>
  static std::string choices_text(const std::vector<std::string>& names, Code code) {
    std::string s;
    for (size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + code(names[i]);
    return s;
  }
  static std::string unknown_value(const std::string& word, const std::vector<std::string>& names) {
    std::string m = "unknown value; must be one of " + names_text(names);
    const std::string near = closest_word(word, names);
    if (!near.empty()) m += "; did you mean " + toml_quote(near) + "?";
    return m;
  }
};

}  // namespace gridsph
