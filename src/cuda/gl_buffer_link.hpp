#pragma once
// An OpenGL buffer registered with the CUDA runtime (CUDA-OpenGL interop), for the live view's
// device frames (model/device_frames.hpp, cuda/device_frames.cuh). The one place that calls the
// cudaGraphicsGL* functions: gl_buffer_link.cu in builds with the live view (its header pulls in
// GL), gl_buffer_link_none.cpp otherwise, whose attach() says interop is not built. Every call
// is made on the thread whose GL context owns the buffer.
#include <cuda_runtime.h>

#include <cstddef>

namespace gridsph::cuda_detail {

class GlBufferLink {
 public:
  GlBufferLink() = default;
  ~GlBufferLink();  // unmaps and unregisters what is left, without throwing
  GlBufferLink(const GlBufferLink&) = delete;
  GlBufferLink& operator=(const GlBufferLink&) = delete;

  // Registers the buffer, write-discard (the device only writes it). Throws std::runtime_error
  // with the runtime's reason where interop is not available (the GL context is not on this
  // device: another GPU, a software renderer; or a build without it).
  void attach(unsigned gl_buffer);
  // Maps the buffer for the work of `stream`: its device address and size in bytes.
  void* map(cudaStream_t stream, size_t* bytes);
  // Hands the buffer back to GL once the work of `stream` so far is done.
  void unmap(cudaStream_t stream);
  void detach();
  bool attached() const { return res_ != nullptr; }

 private:
  cudaGraphicsResource_t res_ = nullptr;
  bool mapped_ = false;
};

}  // namespace gridsph::cuda_detail
