// Compile check (never run): cuda/launch.cuh under nvcc, with the kernel shapes the backend
// uses (templates, structs by value, __launch_bounds__, int and dim3 configurations).
#include "cuda/launch.cuh"

#include <cstdint>

namespace {

struct View {
  int n;
  float* x;
};

template <int D>
__global__ void __launch_bounds__(128) scale_kernel(View v, float s) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < v.n) v.x[i] *= s * float(D);
}

__global__ void iota_kernel(int32_t* out, int n) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) out[i] = i;
}

}  // namespace

void launch_nvcc_check(View v, int32_t* out, int n, cudaStream_t s) {
  gridsph::cuda_detail::launch("scale_kernel", scale_kernel<3>, (v.n + 127) / 128, 128, s, v, 2.0f);
  gridsph::cuda_detail::launch("iota_kernel", iota_kernel, dim3((n + 255) / 256, 1, 1), dim3(256), s, out, n);
}
