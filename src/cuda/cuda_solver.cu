// Device detection and the run-time switch over precision policies of the CUDA backend.
#include "cuda/cuda_solver.hpp"

#include <cuda_runtime.h>

#include <fmt/format.h>
#include <stdexcept>

#include "core/precision.hpp"
#include "cuda/cuda_factories.hpp"

namespace gridsph {
namespace {
// The names of GRIDSPH_FOR_EACH_POLICY, "double, single, grid, gridf" (this library does not link
// gridsph_lib, where precision_names() lives).
std::string policy_names() {
  std::string s;
#define GRIDSPH_CUDA_NAME(P) s += std::string(s.empty() ? "" : ", ") + P::name;
  GRIDSPH_FOR_EACH_POLICY(GRIDSPH_CUDA_NAME)
#undef GRIDSPH_CUDA_NAME
  return s;
}
}  // namespace

bool cuda_device_available(std::string* why) {
  int count = 0;
  const cudaError_t e = cudaGetDeviceCount(&count);
  if (e != cudaSuccess) {
    if (why) *why = fmt::format("{} ({})", cudaGetErrorString(e), cudaGetErrorName(e));
    cudaGetLastError();  // clear the runtime's last-error state
    return false;
  }
  if (count <= 0) {
    if (why) *why = "the CUDA runtime found no device";
    return false;
  }
  if (why) why->clear();
  return true;
}

std::unique_ptr<Solver> make_cuda_solver(const SolverSetup& s, const std::string& precision) {
  // The precision is checked first, so a wrong name is reported as such on any machine.
  bool known = false;
#define GRIDSPH_CUDA_KNOWN(P) known = known || precision == P::name;
  GRIDSPH_FOR_EACH_POLICY(GRIDSPH_CUDA_KNOWN)
#undef GRIDSPH_CUDA_KNOWN
  if (!known)
    throw std::invalid_argument(fmt::format("unknown precision '{}' (expected {})", precision, policy_names()));
  std::string why;
  if (!cuda_device_available(&why))
    throw BackendUnavailable(fmt::format("the cuda backend needs a CUDA device, and none is usable here: {}", why));
#define GRIDSPH_CUDA_CASE(P) \
  if (precision == P::name) return cuda_detail::make_cuda_solver_for<P>(s);
  GRIDSPH_FOR_EACH_POLICY(GRIDSPH_CUDA_CASE)
#undef GRIDSPH_CUDA_CASE
  throw std::invalid_argument(fmt::format("unknown precision '{}' (expected {})", precision, policy_names()));
}

}  // namespace gridsph
