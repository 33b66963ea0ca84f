#pragma once
// Stand-in for CUDA's cuda_gl_interop.h on the emulated device: registering an OpenGL buffer
// object. The map/unmap calls are declared in cuda_runtime.h, as in the real headers. Defined in
// gridsph_cuda_emu_gl (gl_interop.cpp), which needs a current GL context on the calling thread,
// as the real runtime does.
#if defined(__CUDACC__)
#error "src/cuda/emu/include/cuda_gl_interop.h is the emulated CUDA runtime, only for host C++ builds: it must not be on an nvcc include path"
#endif
#include <cuda_runtime.h>

// GLuint, without a GL header (the real one includes GL/gl.h; ours leaves the GL loader to the caller).
cudaError_t cudaGraphicsGLRegisterBuffer(struct cudaGraphicsResource** resource, unsigned int buffer,
                                         unsigned int flags);
