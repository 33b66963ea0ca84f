#pragma once
// Stand-in for the CUDA runtime header when gridsph's .cu sources are compiled as plain C++ for the
// emulated CUDA device (gridsph_cuda_emu_runtime). Same names and signatures as CUDA's, C++
// linkage, so an object built against the real header never links against this one by mistake.
//
// Streams and events are synchronous: work runs inside the call that enqueues it.
#if defined(__CUDACC__)
#error "src/cuda/emu/include/cuda_runtime.h is the emulated CUDA runtime, only for host C++ builds: it must not be on an nvcc include path"
#endif
#if defined(__CUDA_RUNTIME_H__)
#error "the real cuda_runtime.h was included before the gridsph emulated one: two CUDA runtimes in one file"
#endif
#define GRIDSPH_EMU_CUDA_RUNTIME 1

#include <cstddef>
// The real header brings the C math functions into device code's global namespace (::isfinite).
#include <cmath>
#include <math.h>

#include "gridsph_emu/device_builtins.hpp"
#include "gridsph_emu/runtime_types.hpp"

// ---- device management ------------------------------------------------------------------------
cudaError_t cudaGetDeviceCount(int* count);
cudaError_t cudaGetDevice(int* device);
cudaError_t cudaSetDevice(int device);
cudaError_t cudaGetDeviceProperties(cudaDeviceProp* prop, int device);
cudaError_t cudaDeviceSynchronize();
cudaError_t cudaMemGetInfo(size_t* free, size_t* total);

// ---- errors -----------------------------------------------------------------------------------
// The calling thread's last error: returned and reset / returned only.
cudaError_t cudaGetLastError();
cudaError_t cudaPeekAtLastError();
const char* cudaGetErrorName(cudaError_t error);
const char* cudaGetErrorString(cudaError_t error);

// ---- memory -----------------------------------------------------------------------------------
cudaError_t cudaMalloc(void** devPtr, size_t size);
cudaError_t cudaFree(void* devPtr);
cudaError_t cudaMallocHost(void** ptr, size_t size);
cudaError_t cudaFreeHost(void* ptr);
cudaError_t cudaMemcpy(void* dst, const void* src, size_t count, cudaMemcpyKind kind);
cudaError_t cudaMemcpyAsync(void* dst, const void* src, size_t count, cudaMemcpyKind kind, cudaStream_t stream = 0);
cudaError_t cudaMemset(void* devPtr, int value, size_t count);
cudaError_t cudaMemsetAsync(void* devPtr, int value, size_t count, cudaStream_t stream = 0);
cudaError_t cudaPointerGetAttributes(cudaPointerAttributes* attributes, const void* ptr);

// The C++ conveniences of the real header: typed pointers without the cast.
template <class T>
cudaError_t cudaMalloc(T** devPtr, size_t size) {
  return cudaMalloc(reinterpret_cast<void**>(devPtr), size);
}
template <class T>
cudaError_t cudaMallocHost(T** ptr, size_t size) {
  return cudaMallocHost(reinterpret_cast<void**>(ptr), size);
}

// ---- streams and events -----------------------------------------------------------------------
cudaError_t cudaStreamCreate(cudaStream_t* pStream);
cudaError_t cudaStreamCreateWithFlags(cudaStream_t* pStream, unsigned int flags);
cudaError_t cudaStreamDestroy(cudaStream_t stream);
cudaError_t cudaStreamSynchronize(cudaStream_t stream);
cudaError_t cudaStreamWaitEvent(cudaStream_t stream, cudaEvent_t event, unsigned int flags = 0);
cudaError_t cudaEventCreate(cudaEvent_t* event);
cudaError_t cudaEventCreateWithFlags(cudaEvent_t* event, unsigned int flags);
cudaError_t cudaEventDestroy(cudaEvent_t event);
cudaError_t cudaEventRecord(cudaEvent_t event, cudaStream_t stream = 0);
cudaError_t cudaEventSynchronize(cudaEvent_t event);
cudaError_t cudaEventElapsedTime(float* ms, cudaEvent_t start, cudaEvent_t end);

// ---- graphics interop (the GL side: cuda_gl_interop.h, built with the live view) -------------
cudaError_t cudaGraphicsUnregisterResource(cudaGraphicsResource_t resource);
cudaError_t cudaGraphicsMapResources(int count, cudaGraphicsResource_t* resources, cudaStream_t stream = 0);
cudaError_t cudaGraphicsUnmapResources(int count, cudaGraphicsResource_t* resources, cudaStream_t stream = 0);
cudaError_t cudaGraphicsResourceGetMappedPointer(void** devPtr, size_t* size, cudaGraphicsResource_t resource);

// ---- kernel launches (gridsph_emu::launch stands in for <<<>>>) and the emulation's controls ----
#include "gridsph_emu/emu.hpp"
#include "gridsph_emu/launch.hpp"
