// _gridsph: the simulator as a Python extension (pybind11). Its classes are thin: the case goes
// through the case reader (src/case), the run through RunSession (src/run), as in the program.
#include "bindings.hpp"

// The same sources make two modules: _gridsph with the program's backend, and in a build with
// the emulated CUDA device (GRIDSPH_CUDA_EMULATION) _gridsph_emulated, whose cuda backend runs on
// it (a test configuration: gridsph imports it when GRIDSPH_PYTHON_DEVICE=emulated).
#ifndef GRIDSPH_PY_MODULE
#define GRIDSPH_PY_MODULE _gridsph
#endif

PYBIND11_MODULE(GRIDSPH_PY_MODULE, m) {
  m.doc() = "gridsph's C++ core; use the gridsph package, which wraps it";
  m.attr("__version__") = GRIDSPH_VERSION;
  gridsph::py::add_errors(m);
  gridsph::py::add_case(m);
  gridsph::py::add_simulation(m);
}
