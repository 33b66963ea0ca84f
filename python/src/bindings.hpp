#pragma once
// The pieces of the _gridsph extension (python/gridsph/__init__.py wraps it): one function per
// file that adds its classes to the module.
#include <pybind11/pybind11.h>

namespace gridsph::py {

void add_errors(pybind11::module_& m);
void add_case(pybind11::module_& m);
void add_simulation(pybind11::module_& m);

}  // namespace gridsph::py
