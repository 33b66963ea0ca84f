#pragma once
// GRIDSPH_HD marks functions callable from both host and device code. Under nvcc it expands to
// __host__ __device__, elsewhere to nothing, so the physics headers compile unchanged for CPU and CUDA.
#if defined(__CUDACC__)
#define GRIDSPH_HD __host__ __device__ __forceinline__
#else
#define GRIDSPH_HD inline
#endif

// GRIDSPH_HD, and inlined on the host too whatever the compiler's size limits: for per-pair
// functions called from the CPU's SIMD lane loops, where one call left out of line keeps the
// whole loop scalar (measured: the configurable scheme's sweep ran at a third of its speed).
#if defined(__CUDACC__)
#define GRIDSPH_HD_INLINE GRIDSPH_HD
#define GRIDSPH_LANE_INLINE
#else
#define GRIDSPH_HD_INLINE inline __attribute__((always_inline))
#define GRIDSPH_LANE_INLINE __attribute__((always_inline))  // after a lambda's parameter list
#endif

// Before a GRIDSPH_HD template that calls a functor it is handed (the field-list visitors): with
// a host-only functor, such as a host lambda, the instance is then host-only, as it is only ever
// called from host code, instead of nvcc warning "calling a __host__ function from a __host__
// __device__ function" (warning 20011) for every instance.
#if defined(__CUDACC__)
#define GRIDSPH_HD_CALLS_FUNCTOR _Pragma("nv_exec_check_disable")
#else
#define GRIDSPH_HD_CALLS_FUNCTOR
#endif

#include <cmath>

namespace gridsph {
// Precision-preserving math wrappers: sqrtf for float, sqrt for double, on host and device alike,
// so a float policy never silently promotes to double through an overload.
GRIDSPH_HD float gsqrt(float x) { return sqrtf(x); }
GRIDSPH_HD double gsqrt(double x) { return sqrt(x); }
GRIDSPH_HD float gfloor(float x) { return floorf(x); }
GRIDSPH_HD double gfloor(double x) { return floor(x); }
GRIDSPH_HD bool gisfinite(double x) {
#if defined(__CUDA_ARCH__)
  return ::isfinite(x);
#else
  return std::isfinite(x);
#endif
}
template <class T>
GRIDSPH_HD T gmin(T a, T b) { return b < a ? b : a; }
template <class T>
GRIDSPH_HD T gmax(T a, T b) { return a < b ? b : a; }
}  // namespace gridsph
