// CUDA-OpenGL buffer interop on the emulated device. A registered buffer is mapped into a device
// allocation of its own (a shadow, fresh at every map: a pointer kept past the unmap is a use
// after free that faults), which unmapping copies into the GL buffer with glBufferSubData. So the
// device work between map and unmap runs against device memory as on a GPU, with every check of
// the emulation (host access, bounds, kernel arguments), and the GL side sees the result as a
// real driver would hand it over. Needs the buffer's GL context current on the calling thread.
#include <epoxy/gl.h>

#include <cuda_gl_interop.h>

#include <mutex>
#include <set>

#include "device_state.hpp"

struct cudaGraphicsResource {
  GLuint buffer = 0;
  size_t bytes = 0;
  unsigned flags = 0;
  void* shadow = nullptr;  // while mapped
};

namespace {
using namespace gridsph_emu::detail;

std::set<cudaGraphicsResource*>& registered() {
  static std::set<cudaGraphicsResource*> s;
  return s;
}

// The buffer's size in bytes (-1: not a buffer), leaving the GL_ARRAY_BUFFER binding as it was.
GLint64 buffer_bytes(GLuint buffer) {
  if (!glIsBuffer(buffer)) return -1;
  GLint prev = 0;
  glGetIntegerv(GL_ARRAY_BUFFER_BINDING, &prev);
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  GLint64 size = 0;
  glGetBufferParameteri64v(GL_ARRAY_BUFFER, GL_BUFFER_SIZE, &size);
  glBindBuffer(GL_ARRAY_BUFFER, GLuint(prev));
  return size;
}

// Copies between the GL buffer and the shadow (whose pages the emulation opens for it).
void transfer(const cudaGraphicsResource& r, bool to_gl) {
  Allocation* a = find_allocation(reinterpret_cast<uintptr_t>(r.shadow));
  Window open(a, nullptr);
  GLint prev = 0;
  glGetIntegerv(GL_ARRAY_BUFFER_BINDING, &prev);
  glBindBuffer(GL_ARRAY_BUFFER, r.buffer);
  if (to_gl)
    glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(r.bytes), r.shadow);
  else
    glGetBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(r.bytes), r.shadow);
  glBindBuffer(GL_ARRAY_BUFFER, GLuint(prev));
}

cudaError_t check_resource(const char* op, cudaGraphicsResource* r) {
  if (r == nullptr || registered().count(r) == 0)
    return fail(cudaErrorInvalidResourceHandle, op, "%p is not a registered graphics resource", static_cast<void*>(r));
  return cudaSuccess;
}

// What map and unmap share: the checks of the call, then fn(op, i, resource) for each resource
// under the device's lock, stopping at the first error.
template <class Fn>
cudaError_t for_each_resource(const char* op, int count, cudaGraphicsResource_t* resources, cudaStream_t stream,
                              Fn&& fn) {
  refuse_in_kernel(op);
  if (count < 0 || (count > 0 && resources == nullptr)) return fail(cudaErrorInvalidValue, op, "no resources given");
  std::lock_guard lock(device().mutex);
  if (const cudaError_t e = check_stream(op, stream); e != cudaSuccess) return e;
  for (int i = 0; i < count; ++i) {
    if (const cudaError_t e = check_resource(op, resources[i]); e != cudaSuccess) return e;
    if (const cudaError_t e = fn(op, i, *resources[i]); e != cudaSuccess) return e;
  }
  return cudaSuccess;
}

}  // namespace

cudaError_t cudaGraphicsGLRegisterBuffer(cudaGraphicsResource** resource, unsigned int buffer, unsigned int flags) {
  const char* op = "cudaGraphicsGLRegisterBuffer";
  refuse_in_kernel(op);
  if (resource == nullptr) return fail(cudaErrorInvalidValue, op, "resource is null");
  if (flags > cudaGraphicsRegisterFlagsWriteDiscard)
    return fail(cudaErrorInvalidValue, op, "flags 0x%x are not buffer registration flags", flags);
  std::lock_guard lock(device().mutex);
  const GLint64 bytes = buffer_bytes(buffer);
  if (bytes < 0) return fail(cudaErrorInvalidValue, op, "GL name %u is not a buffer object", buffer);
  if (bytes == 0) return fail(cudaErrorInvalidValue, op, "GL buffer %u has no storage (glBufferData first)", buffer);
  auto* r = new cudaGraphicsResource{GLuint(buffer), size_t(bytes), flags, nullptr};
  registered().insert(r);
  *resource = r;
  return cudaSuccess;
}

cudaError_t cudaGraphicsUnregisterResource(cudaGraphicsResource_t resource) {
  const char* op = "cudaGraphicsUnregisterResource";
  refuse_in_kernel(op);
  std::lock_guard lock(device().mutex);
  if (const cudaError_t e = check_resource(op, resource); e != cudaSuccess) return e;
  if (resource->shadow) return fail(cudaErrorAlreadyMapped, op, "the resource is still mapped: unmap it first");
  registered().erase(resource);
  delete resource;
  return cudaSuccess;
}

cudaError_t cudaGraphicsMapResources(int count, cudaGraphicsResource_t* resources, cudaStream_t stream) {
  return for_each_resource("cudaGraphicsMapResources", count, resources, stream,
                           [](const char* op, int i, cudaGraphicsResource& r) {
    if (r.shadow) return fail(cudaErrorAlreadyMapped, op, "resource %d is mapped already", i);
    // Registration holds the buffer's storage: glBufferData after it replaced that storage.
    if (const GLint64 now = buffer_bytes(r.buffer); now != GLint64(r.bytes))
      return fail(cudaErrorMapBufferObjectFailed, op,
                  "GL buffer %u holds %lld bytes where it held %zu when registered: its storage was replaced "
                  "(glBufferData) after registration",
                  r.buffer, (long long)now, r.bytes);
    if (const cudaError_t e = allocate(op, &r.shadow, r.bytes, MemKind::device); e != cudaSuccess) return e;
    if (!(r.flags & cudaGraphicsRegisterFlagsWriteDiscard)) transfer(r, false);
    return cudaSuccess;
  });
}

cudaError_t cudaGraphicsUnmapResources(int count, cudaGraphicsResource_t* resources, cudaStream_t stream) {
  return for_each_resource("cudaGraphicsUnmapResources", count, resources, stream,
                           [](const char* op, int i, cudaGraphicsResource& r) {
    if (!r.shadow) return fail(cudaErrorNotMapped, op, "resource %d is not mapped", i);
    if (!(r.flags & cudaGraphicsRegisterFlagsReadOnly)) transfer(r, true);
    const cudaError_t e = release(op, r.shadow, MemKind::device);
    r.shadow = nullptr;
    return e;
  });
}

cudaError_t cudaGraphicsResourceGetMappedPointer(void** devPtr, size_t* size, cudaGraphicsResource_t resource) {
  const char* op = "cudaGraphicsResourceGetMappedPointer";
  refuse_in_kernel(op);
  if (devPtr == nullptr || size == nullptr) return fail(cudaErrorInvalidValue, op, "devPtr or size is null");
  std::lock_guard lock(device().mutex);
  if (const cudaError_t e = check_resource(op, resource); e != cudaSuccess) return e;
  if (!resource->shadow) return fail(cudaErrorNotMapped, op, "the resource is not mapped");
  *devPtr = resource->shadow;
  *size = resource->bytes;
  return cudaSuccess;
}
