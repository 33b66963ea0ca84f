// Errors of the emulated CUDA runtime: the per-thread last error, the runtime's names and strings
// for each code (the real runtime's wording), and the messages the emulation prints.
#include <cstdarg>
#include <cstdio>
#include <cstdlib>

#include "device_state.hpp"

namespace gridsph_emu::detail {
namespace {
// The real runtime keeps the last error per host thread.
thread_local cudaError_t t_last_error = cudaSuccess;
}  // namespace

void set_last_error(cudaError_t e) { t_last_error = e; }

cudaError_t fail(cudaError_t e, const char* op, const char* fmt, ...) {
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  std::fprintf(stderr, "gridsph emulated CUDA: %s: %s (%s)\n", op, msg, cudaGetErrorName(e));
  set_last_error(e);
  return e;
}

void unsupported_in_kernel(const char* what) {
  std::fprintf(stderr,
               "gridsph emulated CUDA: %s in kernel %s is not supported: the threads of a block run one "
               "after another here\n",
               what, t_kernel ? t_kernel : "(none: called outside a kernel)");
  std::abort();
}

void refuse_in_kernel(const char* op) {
  if (!t_kernel) return;
  std::fprintf(stderr, "gridsph emulated CUDA: %s called from kernel %s: device-side runtime calls are not supported\n",
               op, t_kernel);
  std::abort();
}

}  // namespace gridsph_emu::detail

cudaError_t cudaGetLastError() {
  const cudaError_t e = gridsph_emu::detail::t_last_error;
  gridsph_emu::detail::t_last_error = cudaSuccess;
  return e;
}

cudaError_t cudaPeekAtLastError() { return gridsph_emu::detail::t_last_error; }

const char* cudaGetErrorName(cudaError_t error) {
  switch (error) {
    case cudaSuccess: return "cudaSuccess";
    case cudaErrorInvalidValue: return "cudaErrorInvalidValue";
    case cudaErrorMemoryAllocation: return "cudaErrorMemoryAllocation";
    case cudaErrorInitializationError: return "cudaErrorInitializationError";
    case cudaErrorInvalidConfiguration: return "cudaErrorInvalidConfiguration";
    case cudaErrorInvalidDevicePointer: return "cudaErrorInvalidDevicePointer";
    case cudaErrorInvalidMemcpyDirection: return "cudaErrorInvalidMemcpyDirection";
    case cudaErrorInvalidDeviceFunction: return "cudaErrorInvalidDeviceFunction";
    case cudaErrorNoDevice: return "cudaErrorNoDevice";
    case cudaErrorInvalidDevice: return "cudaErrorInvalidDevice";
    case cudaErrorMapBufferObjectFailed: return "cudaErrorMapBufferObjectFailed";
    case cudaErrorUnmapBufferObjectFailed: return "cudaErrorUnmapBufferObjectFailed";
    case cudaErrorAlreadyMapped: return "cudaErrorAlreadyMapped";
    case cudaErrorNotMapped: return "cudaErrorNotMapped";
    case cudaErrorInvalidGraphicsContext: return "cudaErrorInvalidGraphicsContext";
    case cudaErrorInvalidResourceHandle: return "cudaErrorInvalidResourceHandle";
    case cudaErrorNotReady: return "cudaErrorNotReady";
    case cudaErrorIllegalAddress: return "cudaErrorIllegalAddress";
    case cudaErrorLaunchOutOfResources: return "cudaErrorLaunchOutOfResources";
    case cudaErrorLaunchFailure: return "cudaErrorLaunchFailure";
    case cudaErrorNotSupported: return "cudaErrorNotSupported";
    case cudaErrorUnknown: return "cudaErrorUnknown";
  }
  return "unrecognized error code";
}

const char* cudaGetErrorString(cudaError_t error) {
  switch (error) {
    case cudaSuccess: return "no error";
    case cudaErrorInvalidValue: return "invalid argument";
    case cudaErrorMemoryAllocation: return "out of memory";
    case cudaErrorInitializationError: return "initialization error";
    case cudaErrorInvalidConfiguration: return "invalid configuration argument";
    case cudaErrorInvalidDevicePointer: return "invalid device pointer";
    case cudaErrorInvalidMemcpyDirection: return "invalid copy direction for memcpy";
    case cudaErrorInvalidDeviceFunction: return "invalid device function";
    case cudaErrorNoDevice: return "no CUDA-capable device is detected";
    case cudaErrorInvalidDevice: return "invalid device ordinal";
    case cudaErrorMapBufferObjectFailed: return "OpenGL or DirectX buffer mapping failed";
    case cudaErrorUnmapBufferObjectFailed: return "OpenGL or DirectX buffer unmapping failed";
    case cudaErrorAlreadyMapped: return "resource already mapped";
    case cudaErrorNotMapped: return "resource not mapped";
    case cudaErrorInvalidGraphicsContext: return "invalid OpenGL or DirectX context";
    case cudaErrorInvalidResourceHandle: return "invalid resource handle";
    case cudaErrorNotReady: return "device not ready";
    case cudaErrorIllegalAddress: return "an illegal memory access was encountered";
    case cudaErrorLaunchOutOfResources: return "too many resources requested for launch";
    case cudaErrorLaunchFailure: return "unspecified launch failure";
    case cudaErrorNotSupported: return "operation not supported";
    case cudaErrorUnknown: return "unknown error";
  }
  return "unrecognized error code";
}
