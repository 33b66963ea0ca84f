#pragma once
// The one list of precision policies. Everything that names the modes expands it: the solver
// factories of both backends, the names accepted by the case reader, compare and bench
// (model/precision_names.hpp), and the per-policy CUDA translation units, which CMake generates
// by reading this file (src/cuda/CMakeLists.txt): keep exactly one `X(Name)` per line below.
// Adding a policy is a struct in precision.hpp and one line here.
#include "precision.hpp"

#define GRIDSPH_FOR_EACH_POLICY(X) \
  X(DoublePolicy)                  \
  X(SinglePolicy)                  \
  X(GridPolicy)                    \
  X(GridFloatPolicy)
