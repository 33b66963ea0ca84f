// GlBufferLink in a build without the live view: there is no GL buffer to register, so the view
// (which such a build has not either) would take the host path.
#include <stdexcept>

#include "cuda/gl_buffer_link.hpp"

namespace gridsph::cuda_detail {

GlBufferLink::~GlBufferLink() = default;
void GlBufferLink::attach(unsigned) {
  throw std::runtime_error("this build has no CUDA-OpenGL interop (built without the live view)");
}
void* GlBufferLink::map(cudaStream_t, size_t*) { throw std::logic_error("GlBufferLink::map: no buffer attached"); }
void GlBufferLink::unmap(cudaStream_t) {}
void GlBufferLink::detach() {}

}  // namespace gridsph::cuda_detail
