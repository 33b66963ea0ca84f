// Device detection and the run-time switch over precision policies of the CUDA backend.
#include "cuda/cuda_solver.hpp"

#include <cuda_runtime.h>

#include <fmt/format.h>
#include <stdexcept>

#include "core/policy_list.hpp"
#include "cuda/cuda_factories.hpp"
#include "model/precision_names.hpp"

namespace gridsph {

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

std::string cuda_device_name() {
  int dev = 0;
  cudaDeviceProp prop{};
  if (cudaGetDevice(&dev) != cudaSuccess || cudaGetDeviceProperties(&prop, dev) != cudaSuccess) {
    cudaGetLastError();
    return "unknown CUDA device";
  }
  return prop.name;
}

std::unique_ptr<Solver> make_cuda_solver(const SolverSetup& s, const std::string& precision) {
  // The precision is checked first, so a wrong name is reported as such on any machine.
  if (!is_precision_name(precision))
    throw std::invalid_argument(
        fmt::format("unknown precision '{}' (expected {})", precision, precision_names_text()));
  std::string why;
  if (!cuda_device_available(&why))
    throw BackendUnavailable(fmt::format("the cuda backend needs a CUDA device, and none is usable here: {}", why));
#define GRIDSPH_CUDA_CASE(P) \
  if (precision == P::name) return cuda_detail::make_cuda_solver_for<P>(s);
  GRIDSPH_FOR_EACH_POLICY(GRIDSPH_CUDA_CASE)
#undef GRIDSPH_CUDA_CASE
  throw std::invalid_argument(fmt::format("unknown precision '{}' (expected {})", precision, precision_names_text()));
}

}  // namespace gridsph
