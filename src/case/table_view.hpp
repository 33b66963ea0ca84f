#pragma once
// Typed, located access to the tables of a parsed case file, shared by the section readers
// (case_reader.cpp, measure_reader.cpp): every error names the file, line, key and value.
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "case/toml_context.hpp"
#include "model/case_config.hpp"

namespace gridsph {

// Typed access to one section (table) of the case, with errors located at the offending value,
// or at the section header when a required key is missing.
class View {
 public:
  View(const TomlContext& ctx, const toml::table* t, std::string prefix)
      : ctx_(ctx), t_(t), prefix_(std::move(prefix)) {}

  bool present() const { return t_ != nullptr; }
  bool has(const char* k) const { return node(k) != nullptr; }
  const toml::node* node(const char* k) const { return t_ ? t_->get(k) : nullptr; }
  std::string key(const char* k) const { return prefix_ + "." + k; }

  [[noreturn]] void fail(const char* k, const std::string& msg) const {
    ctx_.fail(node(k), key(k), msg, t_);
  }
  void check(bool ok, const char* k, const std::string& msg) const {
    if (!ok) fail(k, msg);
  }
  void require(const char* k) const {
    if (!has(k)) fail(k, "is required");
  }

  double number(const char* k, double def) const {
    const toml::node* n = node(k);
    if (!n) return def;
    return as_number(n, k);
  }
  double number_req(const char* k) const {
    require(k);
    return number(k, 0);
  }
  int integer(const char* k, int def) const {
    const toml::node* n = node(k);
    if (!n) return def;
    if (!n->is_integer()) fail(k, "must be an integer");
    int64_t v = n->as_integer()->get();
    if (v < -1000000000 || v > 1000000000) fail(k, "is out of range");
    return int(v);
  }
  bool boolean(const char* k, bool def) const {
    const toml::node* n = node(k);
    if (!n) return def;
    if (!n->is_boolean()) fail(k, "must be true or false");
    return n->as_boolean()->get();
  }
  std::string string(const char* k, const std::string& def) const {
    const toml::node* n = node(k);
    if (!n) return def;
    if (!n->is_string()) fail(k, "must be a string");
    return n->as_string()->get();
  }
  // An array of exactly `dim` numbers; unused components stay 0.
  Vec3d vec(const char* k, int dim, const Vec3d& def) const {
    const toml::node* n = node(k);
    if (!n) return def;
    const toml::array* a = n->as_array();
    if (!a) fail(k, fmt::format("must be an array of {} numbers", dim));
    if (int(a->size()) != dim)
      fail(k, fmt::format("must have {} numbers (the case's dimension), not {}", dim, a->size()));
    Vec3d v{0, 0, 0};
    for (int d = 0; d < dim; ++d) {
      const toml::node& e = (*a)[size_t(d)];
      if (!e.is_integer() && !e.is_floating_point()) fail(k, "must contain numbers only");
      v[d] = as_number(&e, k);
    }
    return v;
  }
  // An array of exactly `dim` booleans.
  std::array<bool, 3> flags(const char* k, int dim) const {
    std::array<bool, 3> v{false, false, false};
    const toml::node* n = node(k);
    if (!n) return v;
    const toml::array* a = n->as_array();
    if (!a || int(a->size()) != dim)
      fail(k, fmt::format("must be an array of {} booleans (one per axis, the case's dimension)", dim));
    for (int d = 0; d < dim; ++d) {
      const toml::node& e = (*a)[size_t(d)];
      if (!e.is_boolean()) fail(k, "must contain true or false only");
      v[size_t(d)] = e.as_boolean()->get();
    }
    return v;
  }
  Vec3d vec_req(const char* k, int dim) const {
    require(k);
    return vec(k, dim, {0, 0, 0});
  }

  void positive(const char* k, double v) const { check(v > 0, k, "must be > 0"); }
  void non_negative(const char* k, double v) const { check(v >= 0, k, "must be >= 0"); }

 private:
  double as_number(const toml::node* n, const char* k) const {
    double v;
    if (n->is_integer())
      v = double(n->as_integer()->get());
    else if (n->is_floating_point())
      v = n->as_floating_point()->get();
    else
      fail(k, "must be a number");
    if (!std::isfinite(v)) fail(k, "must be a finite number");
    return v;
  }

  const TomlContext& ctx_;
  const toml::table* t_;
  std::string prefix_;
};

inline const toml::table* section(const toml::table& root, const char* name) { return root[name].as_table(); }

// The tables of an array-of-tables section ([[fluid]]), each with its "fluid[i]" prefix.
inline std::vector<View> sections(const TomlContext& ctx, const toml::table& root, const char* name,
                           const std::string& parent = "") {
  std::vector<View> v;
  if (const toml::array* a = root[name].as_array())
    for (size_t i = 0; i < a->size(); ++i)
      v.emplace_back(ctx, (*a)[i].as_table(), fmt::format("{}{}[{}]", parent, name, i));
  return v;
}

}  // namespace gridsph
