#pragma once
// The CUDA backend's one way to launch a kernel:
//   launch("name", kernel, grid, block, stream, args...)
// Under nvcc it is kernel<<<grid, block, 0, stream>>>(args...); compiled as plain C++ against the
// emulated CUDA device (src/cuda/emu/include) it is gridsph_emu::launch, which runs the grid on
// the host. Either way the launch is checked at once, as GRIDSPH_CUDA_LAUNCH_CHECK does: a
// configuration error throws std::runtime_error naming the kernel (execution errors show up at
// the next synchronisation, as with any asynchronous launch).
#include <cuda_runtime.h>

#include <stdexcept>
#include <string>
#include <utility>

#if !defined(__CUDACC__) && !defined(GRIDSPH_EMU_CUDA_RUNTIME)
#error "cuda/launch.cuh: compile with nvcc, or as C++ with src/cuda/emu/include (the emulated CUDA device) on the include path"
#endif

namespace gridsph::cuda_detail {

[[noreturn]] inline void throw_launch_error(const char* name, cudaError_t e) {
  throw std::runtime_error(std::string("CUDA error in launch of kernel ") + name + ": " + cudaGetErrorName(e) + ": " +
                           cudaGetErrorString(e));
}

// grid and block take an int (1-D) or a dim3; no dynamic shared memory.
template <class... Params, class... Args>
void launch(const char* name, void (*kernel)(Params...), dim3 grid, dim3 block, cudaStream_t stream, Args&&... args) {
#if defined(__CUDACC__)
  kernel<<<grid, block, 0, stream>>>(std::forward<Args>(args)...);
#else
  (void)gridsph_emu::launch(name, kernel, grid, block, 0, stream, std::forward<Args>(args)...);
#endif
  // The launch's own error is the last error on both: read (and clear) it, as the backend's
  // GRIDSPH_CUDA_LAUNCH_CHECK does after <<<>>>.
  const cudaError_t e = cudaGetLastError();
  if (e != cudaSuccess) throw_launch_error(name, e);
}

}  // namespace gridsph::cuda_detail
