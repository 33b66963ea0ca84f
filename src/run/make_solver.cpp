#include "run/make_solver.hpp"

#include <fmt/format.h>

#include "cpu/cpu_solver.hpp"
#include "cuda/cuda_solver.hpp"

namespace gridsph {

std::unique_ptr<Solver> make_solver(const SolverSetup& setup, const std::string& backend,
                                    const std::string& precision) {
  if (backend == "cpu") return make_cpu_solver(setup, precision);
  // The CUDA library linked into this program: the real one, or the stand-in of a build without
  // CUDA, which throws BackendUnavailable (src/cuda/cuda_unavailable.cpp).
  if (backend == "cuda") return make_cuda_solver(setup, precision);
  throw std::invalid_argument(fmt::format("unknown backend '{}' (expected cpu or cuda)", backend));
}

}  // namespace gridsph
