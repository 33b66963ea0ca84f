// The emulated CUDA-OpenGL buffer interop (gl_interop.cpp) against a real GL context: Mesa's
// software renderer through EGL's surfaceless platform, so no display or X server is needed.
// Checks what the CUDA runtime promises: a mapped buffer is device memory whose contents reach GL
// at the unmap, write-discard starts from undefined contents, and the protocol's errors (map
// twice, unmap or query unmapped, unregister mapped, storage replaced after registration) come
// back as the real runtime's error codes; host code on the mapped memory and a kernel given the
// pointer after the unmap are stopped by the emulator's checks.
#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cuda_gl_interop.h>
#include <cuda_runtime.h>
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <vector>

#include "cuda/launch.cuh"

using gridsph::cuda_detail::launch;

namespace {

__global__ void add_kernel(float* v, int n, float x) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) v[i] += x;
}

__global__ void set_kernel(float* v, int n, float x) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) v[i] = x + float(i);
}

// A GL 3.3 core context with no surface, current on this thread for the test's lifetime.
class GlContext {
 public:
  GlContext() {
    display_ = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor)) return;
    eglBindAPI(EGL_OPENGL_API);
    const EGLint attrs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context_ = eglCreateContext(display_, nullptr, EGL_NO_CONTEXT, attrs);
    ok_ = context_ != EGL_NO_CONTEXT && eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
  }
  ~GlContext() {
    if (context_ != EGL_NO_CONTEXT) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display_, context_);
    }
    if (display_ != EGL_NO_DISPLAY) eglTerminate(display_);
  }
  bool ok() const { return ok_; }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  bool ok_ = false;
};

GLuint make_buffer(const std::vector<float>& data) {
  GLuint b = 0;
  glGenBuffers(1, &b);
  glBindBuffer(GL_ARRAY_BUFFER, b);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(), GL_STREAM_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  return b;
}

std::vector<float> read_buffer(GLuint b, size_t n) {
  std::vector<float> out(n);
  glBindBuffer(GL_ARRAY_BUFFER, b);
  glGetBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(n * sizeof(float)), out.data());
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  return out;
}

// A new GL buffer of n floats, registered with `flags` and mapped: what most tests start from.
struct MappedBuffer {
  GLuint buffer = 0;
  cudaGraphicsResource_t r = nullptr;
  void* p = nullptr;
  size_t bytes = 0;
};
MappedBuffer map_new_buffer(const std::vector<float>& init, unsigned flags) {
  MappedBuffer m;
  m.buffer = make_buffer(init);
  EXPECT_EQ(cudaGraphicsGLRegisterBuffer(&m.r, m.buffer, flags), cudaSuccess);
  EXPECT_EQ(cudaGraphicsMapResources(1, &m.r, nullptr), cudaSuccess);
  EXPECT_EQ(cudaGraphicsResourceGetMappedPointer(&m.p, &m.bytes, m.r), cudaSuccess);
  return m;
}

class CudaEmuGlInterop : public ::testing::Test {
 protected:
  void SetUp() override {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    ASSERT_TRUE(gl_.ok()) << "no GL context from EGL's surfaceless platform (Mesa's libegl-mesa0, "
                             "scripts/install_deps.sh)";
  }
  GlContext gl_;
};

}  // namespace

TEST_F(CudaEmuGlInterop, MappedBufferIsDeviceMemoryWhoseContentsReachGl) {
  const int n = 1000;
  std::vector<float> init(n);
  for (int i = 0; i < n; ++i) init[size_t(i)] = float(i);
  auto [b, r, p, bytes] = map_new_buffer(init, cudaGraphicsRegisterFlagsNone);
  ASSERT_EQ(bytes, n * sizeof(float));
  cudaPointerAttributes attr{};
  ASSERT_EQ(cudaPointerGetAttributes(&attr, p), cudaSuccess);
  EXPECT_EQ(attr.type, cudaMemoryTypeDevice);
  launch("add", add_kernel, (n + 255) / 256, 256, nullptr, static_cast<float*>(p), n, 0.5f);
  std::vector<float> seen(n);  // what the device sees: GL's contents (not write-discard) plus 0.5
  ASSERT_EQ(cudaMemcpy(seen.data(), p, bytes, cudaMemcpyDeviceToHost), cudaSuccess);
  for (int i = 0; i < n; ++i) ASSERT_EQ(seen[size_t(i)], float(i) + 0.5f) << i;
  EXPECT_EQ(read_buffer(b, n), init) << "GL sees the device's writes only after the unmap";
  ASSERT_EQ(cudaGraphicsUnmapResources(1, &r, nullptr), cudaSuccess);
  EXPECT_EQ(read_buffer(b, n), seen);
  ASSERT_EQ(cudaGraphicsUnregisterResource(r), cudaSuccess);
  glDeleteBuffers(1, &b);
}

TEST_F(CudaEmuGlInterop, WriteDiscardStartsUndefinedAndReachesGl) {
  const int n = 64;
  auto [b, r, p, bytes] = map_new_buffer(std::vector<float>(n, 7.f), cudaGraphicsRegisterFlagsWriteDiscard);
  ASSERT_EQ(bytes, n * sizeof(float));
  std::vector<float> before(n);
  ASSERT_EQ(cudaMemcpy(before.data(), p, bytes, cudaMemcpyDeviceToHost), cudaSuccess);
  for (float v : before) EXPECT_NE(v, 7.f) << "write-discard: GL's contents are not copied in";
  launch("set", set_kernel, 1, n, nullptr, static_cast<float*>(p), n, 100.f);
  ASSERT_EQ(cudaGraphicsUnmapResources(1, &r, nullptr), cudaSuccess);
  const auto after = read_buffer(b, n);
  for (int i = 0; i < n; ++i) EXPECT_EQ(after[size_t(i)], 100.f + float(i));
  // every map is fresh device memory
  ASSERT_EQ(cudaGraphicsMapResources(1, &r, nullptr), cudaSuccess);
  void* q = nullptr;
  ASSERT_EQ(cudaGraphicsResourceGetMappedPointer(&q, &bytes, r), cudaSuccess);
  EXPECT_NE(q, p);
  ASSERT_EQ(cudaGraphicsUnmapResources(1, &r, nullptr), cudaSuccess);
  ASSERT_EQ(cudaGraphicsUnregisterResource(r), cudaSuccess);
  glDeleteBuffers(1, &b);
}

TEST_F(CudaEmuGlInterop, ProtocolErrorsAreTheRuntimesCodes) {
  const GLuint b = make_buffer(std::vector<float>(16, 0.f));
  cudaGraphicsResource_t r = nullptr;
  EXPECT_EQ(cudaGraphicsGLRegisterBuffer(&r, b + 1000, cudaGraphicsRegisterFlagsNone), cudaErrorInvalidValue);
  (void)cudaGetLastError();
  ASSERT_EQ(cudaGraphicsGLRegisterBuffer(&r, b, cudaGraphicsRegisterFlagsWriteDiscard), cudaSuccess);
  void* p = nullptr;
  size_t bytes = 0;
  EXPECT_EQ(cudaGraphicsResourceGetMappedPointer(&p, &bytes, r), cudaErrorNotMapped);
  EXPECT_EQ(cudaGraphicsUnmapResources(1, &r, nullptr), cudaErrorNotMapped);
  ASSERT_EQ(cudaGraphicsMapResources(1, &r, nullptr), cudaSuccess);
  EXPECT_EQ(cudaGraphicsMapResources(1, &r, nullptr), cudaErrorAlreadyMapped);
  EXPECT_EQ(cudaGraphicsUnregisterResource(r), cudaErrorAlreadyMapped);
  ASSERT_EQ(cudaGraphicsUnmapResources(1, &r, nullptr), cudaSuccess);
  // glBufferData after the registration replaced the storage CUDA holds
  glBindBuffer(GL_ARRAY_BUFFER, b);
  glBufferData(GL_ARRAY_BUFFER, 128, nullptr, GL_STREAM_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  EXPECT_EQ(cudaGraphicsMapResources(1, &r, nullptr), cudaErrorMapBufferObjectFailed);
  EXPECT_EQ(cudaGetLastError(), cudaErrorMapBufferObjectFailed);
  ASSERT_EQ(cudaGraphicsUnregisterResource(r), cudaSuccess);
  EXPECT_EQ(cudaGraphicsUnregisterResource(r), cudaErrorInvalidResourceHandle);
  (void)cudaGetLastError();
  glDeleteBuffers(1, &b);
}

TEST_F(CudaEmuGlInterop, HostCodeOnMappedMemoryAborts) {
  EXPECT_DEATH(
      {
        const MappedBuffer m = map_new_buffer(std::vector<float>(256, 0.f), cudaGraphicsRegisterFlagsWriteDiscard);
        static_cast<volatile float*>(m.p)[3] = 1.f;  // the bug: the mapped pointer is device memory
      },
      "host code touched device memory");
}

TEST_F(CudaEmuGlInterop, PointerKeptPastTheUnmapIsRefusedByTheLaunch) {
  auto [b, r, p, bytes] = map_new_buffer(std::vector<float>(256, 0.f), cudaGraphicsRegisterFlagsWriteDiscard);
  ASSERT_EQ(cudaGraphicsUnmapResources(1, &r, nullptr), cudaSuccess);
  // the bug: the mapping's address kept past the unmap (a freed device allocation now)
  EXPECT_THROW(launch("set", set_kernel, 1, 256, nullptr, static_cast<float*>(p), 256, 0.f), std::runtime_error);
  ASSERT_EQ(cudaGraphicsUnregisterResource(r), cudaSuccess);
  glDeleteBuffers(1, &b);
}
