#include <fmt/format.h>

#include "cpu/cpu_solver.hpp"
#include "sim/solver.hpp"
#if GRIDSPH_HAVE_CUDA
#include "cuda/cuda_solver.hpp"
#endif

namespace gridsph {

const char* precision_names() { return "double, single, grid, gridf"; }

std::unique_ptr<Solver> make_solver(const SolverSetup& setup, const std::string& backend,
                                    const std::string& precision) {
  if (backend == "cpu") return make_cpu_solver(setup, precision);
  if (backend == "cuda") {
#if GRIDSPH_HAVE_CUDA
    return make_cuda_solver(setup, precision);
#else
    throw BackendUnavailable(
        "the cuda backend is not in this build (configure with nvcc present and -DGRIDSPH_CUDA=ON)");
#endif
  }
  throw std::invalid_argument(fmt::format("unknown backend '{}' (expected cpu or cuda)", backend));
}

}  // namespace gridsph
