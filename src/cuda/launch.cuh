#pragma once
// PROVISIONAL: replaced by the emulation-aware launch helper.
#include <cuda_runtime.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace gridsph::cuda_detail {

template <class... Params, class... Args>
void launch(const char* name, void (*kernel)(Params...), dim3 grid, dim3 block, cudaStream_t stream, Args&&... args) {
  kernel<<<grid, block, 0, stream>>>(std::forward<Args>(args)...);
  const cudaError_t e = cudaGetLastError();
  if (e != cudaSuccess)
    throw std::runtime_error(std::string("CUDA launch of ") + name + ": " + cudaGetErrorName(e) + ": " +
                             cudaGetErrorString(e));
}

}  // namespace gridsph::cuda_detail
