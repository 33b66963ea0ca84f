// The CUDA entry points of a build without the CUDA backend (no nvcc, or -DGRIDSPH_CUDA=OFF):
// linked instead of gridsph_cuda, so `--backend cuda` fails with a clear message and exit 2.
#include <fmt/format.h>

#include <stdexcept>

#include "cuda/cuda_solver.hpp"
#include "model/precision_names.hpp"

namespace gridsph {

namespace {
constexpr const char* kWhy = "this build of gridsph has no CUDA backend (configure with nvcc present and -DGRIDSPH_CUDA=ON)";
}

bool cuda_device_available(std::string* why) {
  if (why) *why = kWhy;
  return false;
}

std::string cuda_device_name() { return "none"; }

std::unique_ptr<Solver> make_cuda_solver(const SolverSetup&, const std::string& precision) {
  if (!is_precision_name(precision))
    throw std::invalid_argument(
        fmt::format("unknown precision '{}' (expected {})", precision, precision_names_text()));
  throw BackendUnavailable(std::string("the cuda backend is not available: ") + kWhy);
}

}  // namespace gridsph
