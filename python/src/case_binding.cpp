// gridsph.Case's core (_gridsph.CaseCore): reading, setting and getting keys, its resolved TOML.
#include <fstream>
#include <sstream>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <toml++/toml.h>

#include "bindings.hpp"
#include "case/builtin_cases.hpp"
#include "case/case_reader.hpp"
#include "case/input_error.hpp"
#include "case_core.hpp"


namespace gridsph::py {

CaseCore CaseCore::from_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return CaseCore{"", path, {}, read_case_file(path)};  // throws the reader's own error
  std::ostringstream ss;
  ss << in.rdbuf();
  return from_text(ss.str(), path);
}

CaseCore CaseCore::from_text(const std::string& text, const std::string& source) {
  return CaseCore{text, source, {}, read_case_string(text, source)};
}

void CaseCore::set(const std::string& item) {
  std::vector<std::string> next = sets;
  next.push_back(item);
  cfg = read_case_string(text, source, next);
  sets = std::move(next);
}

CaseConfig CaseCore::with(const std::vector<std::string>& extra) const {
  std::vector<std::string> all = sets;
  all.insert(all.end(), extra.begin(), extra.end());
  return read_case_string(text, source, all);
}

namespace {

::pybind11::object to_python(const toml::node& n) {
  if (auto v = n.as_boolean()) return ::pybind11::bool_(v->get());
  if (auto v = n.as_integer()) return ::pybind11::int_(v->get());
  if (auto v = n.as_floating_point()) return ::pybind11::float_(v->get());
  if (auto v = n.as_string()) return ::pybind11::str(v->get());
  if (auto a = n.as_array()) {
    ::pybind11::list l;
    for (const auto& e : *a) l.append(to_python(e));
    return l;
  }
  if (auto t = n.as_table()) {
    ::pybind11::dict d;
    for (const auto& [k, e] : *t) d[::pybind11::str(std::string(k.str()))] = to_python(e);
    return d;
  }
  throw std::runtime_error("a TOML value of a type the module does not convert");
}

// The resolved value of a dotted key (every key has one: the case's TOML lists them all).
::pybind11::object get_key(const CaseCore& c, const std::string& key) {
  const toml::table t = toml::parse(write_case_toml(c.cfg), std::string_view("<resolved case>"));
  const toml::node_view<const toml::node> v = t.at_path(key);
  if (!v) throw InputError(c.source, 0, key, "", "no such key in the resolved case (gridsph check prints them)");
  return to_python(*v.node());
}

}  // namespace

void add_case(::pybind11::module_& m) {
  ::pybind11::class_<CaseCore>(m, "CaseCore")
      .def_static("from_file", &CaseCore::from_file)
      .def_static("from_text", &CaseCore::from_text)
      .def_static("builtin", [] { return CaseCore::from_text(default_case_toml(), "<builtin dam_break_2d>"); })
      .def("set", &CaseCore::set)
      .def("get", &get_key)
      .def("copy", [](const CaseCore& c) { return c; })
      .def("toml", [](const CaseCore& c) { return write_case_toml(c.cfg); })
      .def("resolved", [](const CaseCore& c) { return to_python(toml::parse(write_case_toml(c.cfg), std::string_view("<resolved case>"))); })
      .def_readonly("text", &CaseCore::text)
      .def_readonly("source", &CaseCore::source)
      .def_readonly("sets", &CaseCore::sets)
      .def_property_readonly("name", [](const CaseCore& c) { return c.cfg.name; })
      .def_property_readonly("dim", [](const CaseCore& c) { return c.cfg.dim; });
}

}  // namespace gridsph::py
