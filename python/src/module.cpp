// _gridsph: the simulator as a Python extension (pybind11). Its classes are thin: the case goes
// through the case reader (src/case), the run through RunSession (src/run), as in the program.
#include "bindings.hpp"

PYBIND11_MODULE(_gridsph, m) {
  m.doc() = "gridsph's C++ core; use the gridsph package, which wraps it";
  m.attr("__version__") = GRIDSPH_VERSION;
  gridsph::py::add_errors(m);
  gridsph::py::add_case(m);
  gridsph::py::add_simulation(m);
}
