// The C++ errors as Python exceptions: InputError (bad input: a ValueError naming file, line,
// key and value, as the program's exit-2 message does), SimulationError (the run itself failed:
// instability, too many particles lost) and BackendUnavailable (cuda without a device).
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "case/input_error.hpp"
#include "model/solver.hpp"


namespace gridsph::py {
namespace {
PyObject* g_input_error = nullptr;
PyObject* g_backend_unavailable = nullptr;
}  // namespace

void add_errors(::pybind11::module_& m) {
  // Created once per process and kept for its lifetime (the module is never unloaded).
  g_input_error = PyErr_NewExceptionWithDoc(
      "gridsph._gridsph.InputError",
      "Bad input (case file, TOML text, dict, a key set on a Case, an option): names file, line, key and value "
      "(attributes file, line, key, value, reason).",
      PyExc_ValueError, nullptr);
  m.add_object("InputError", ::pybind11::handle(g_input_error));
  g_backend_unavailable = PyErr_NewExceptionWithDoc(
      "gridsph._gridsph.BackendUnavailable", "The backend cannot run here (cuda without a CUDA build or a device).",
      PyExc_RuntimeError, nullptr);
  m.add_object("BackendUnavailable", ::pybind11::handle(g_backend_unavailable));
  ::pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      ::pybind11::object cls = ::pybind11::reinterpret_borrow<::pybind11::object>(g_input_error);
      ::pybind11::object inst = cls(e.what());
      inst.attr("file") = e.file;
      inst.attr("line") = e.line;
      inst.attr("key") = e.key;
      inst.attr("value") = e.value;
      inst.attr("reason") = e.message;
      PyErr_SetObject(g_input_error, inst.ptr());
    } catch (const BackendUnavailable& e) {
      PyErr_SetString(g_backend_unavailable, e.what());
    }
  });
}

}  // namespace gridsph::py
