// GlBufferLink through the CUDA runtime's OpenGL interop (built with the live view).
#include "cuda/gl_buffer_link.hpp"

#include <cuda_gl_interop.h>

#include <stdexcept>
#include <string>

namespace gridsph::cuda_detail {
namespace {
[[noreturn]] void interop_failed(const char* call, cudaError_t e) {
  (void)cudaGetLastError();  // not sticky: the solver's next check must not see it
  throw std::runtime_error(std::string(call) + ": " + cudaGetErrorName(e) + ": " + cudaGetErrorString(e));
}
}  // namespace

GlBufferLink::~GlBufferLink() {
  if (mapped_) cudaGraphicsUnmapResources(1, &res_, nullptr);
  if (res_) cudaGraphicsUnregisterResource(res_);
  (void)cudaGetLastError();
}

void GlBufferLink::attach(unsigned gl_buffer) {
  detach();
  cudaGraphicsResource_t r = nullptr;
  if (const cudaError_t e = cudaGraphicsGLRegisterBuffer(&r, gl_buffer, cudaGraphicsRegisterFlagsWriteDiscard);
      e != cudaSuccess)
    interop_failed("cudaGraphicsGLRegisterBuffer", e);
  res_ = r;
}

void* GlBufferLink::map(cudaStream_t stream, size_t* bytes) {
  if (!res_) throw std::logic_error("GlBufferLink::map: no buffer attached");
  if (const cudaError_t e = cudaGraphicsMapResources(1, &res_, stream); e != cudaSuccess)
    interop_failed("cudaGraphicsMapResources", e);
  mapped_ = true;
  void* p = nullptr;
  if (const cudaError_t e = cudaGraphicsResourceGetMappedPointer(&p, bytes, res_); e != cudaSuccess) {
    unmap(stream);
    interop_failed("cudaGraphicsResourceGetMappedPointer", e);
  }
  return p;
}

void GlBufferLink::unmap(cudaStream_t stream) {
  if (!mapped_) return;
  mapped_ = false;
  if (const cudaError_t e = cudaGraphicsUnmapResources(1, &res_, stream); e != cudaSuccess)
    interop_failed("cudaGraphicsUnmapResources", e);
}

void GlBufferLink::detach() {
  if (!res_) return;
  if (mapped_) unmap(nullptr);
  const cudaGraphicsResource_t r = res_;
  res_ = nullptr;
  if (const cudaError_t e = cudaGraphicsUnregisterResource(r); e != cudaSuccess)
    interop_failed("cudaGraphicsUnregisterResource", e);
}

}  // namespace gridsph::cuda_detail
