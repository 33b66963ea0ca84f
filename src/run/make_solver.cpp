#include "run/make_solver.hpp"

#include <fmt/format.h>

#include "cpu/cpu_solver.hpp"
#include "cuda/cuda_solver.hpp"
#include "mpi/decomposition_plan.hpp"

namespace gridsph {

namespace {
// A whole run's setup with a periodic axis becomes the share of the one block of a one-process
// decomposition: the same cells, and the halo beyond the ends of the periodic axes that holds
// the images (the solver then exchanges with itself across the wraps).
bool needs_halo(const SolverSetup& s) {
  bool periodic = false;
  for (int d = 0; d < s.dim; ++d) periodic = periodic || s.period[d] > 0;
  return periodic && s.n_fluid_total == 0;
}
}  // namespace

std::unique_ptr<Solver> make_solver(const SolverSetup& setup, const std::string& backend,
                                    const std::string& precision) {
  if (needs_halo(setup)) {
    SolverSetup local = share_of(setup, initial_decomposition(setup, 1), 0);
    local.device = setup.device;
    return make_solver(local, backend, precision);
  }
  if (backend == "cpu") return make_cpu_solver(setup, precision);
  // The CUDA library linked into this program: the real one, or the stand-in of a build without
  // CUDA, which throws BackendUnavailable (src/cuda/cuda_unavailable.cpp).
  if (backend == "cuda") return make_cuda_solver(setup, precision);
  throw std::invalid_argument(fmt::format("unknown backend '{}' (expected cpu or cuda)", backend));
}

}  // namespace gridsph
