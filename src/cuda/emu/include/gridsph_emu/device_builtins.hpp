#pragma once
// What device code sees on the emulated device: CUDA's qualifiers, the built-in index variables
// and the atomic functions. Kernels run as ordinary host functions, one call per CUDA thread.
#include <atomic>
#include <cstdint>

#include "gridsph_emu/runtime_types.hpp"

// Qualifiers: every function is a host function here. __restrict__ is GCC's own keyword already.
// __noinline__ is left alone on purpose: libstdc++ spells __attribute__((__noinline__)).
#define __global__
#define __device__
#define __host__
#define __forceinline__ inline
#define __launch_bounds__(...)
// Block-shared memory needs the threads of a block to run together; here they run one after
// another, so any use is refused at compile time rather than silently given per-thread storage.
#define __shared__ _Pragma("GCC error \"__shared__ memory is not supported by the gridsph emulated CUDA device\"")

inline constexpr int warpSize = 32;

// The built-in indices, per host thread; the launcher sets them before each kernel call.
// Inline and constant-initialised, so a kernel reads them without a TLS wrapper call.
inline thread_local uint3 threadIdx{0, 0, 0};
inline thread_local uint3 blockIdx{0, 0, 0};
inline thread_local dim3 blockDim{1, 1, 1};
inline thread_local dim3 gridDim{1, 1, 1};

namespace gridsph_emu::detail {
// Name of the kernel this host thread is running, or null outside kernels (messages, and the
// refusal of runtime calls from device code).
inline thread_local const char* t_kernel = nullptr;

// Prints "gridsph emulated CUDA: <what> is not supported ..." naming the running kernel; aborts.
[[noreturn]] void unsupported_in_kernel(const char* what);

template <class T>
std::atomic_ref<T> atomic_at(T* p) {
  return std::atomic_ref<T>(*p);
}
template <class T, class Op>
T atomic_update(T* p, Op op) {  // CAS loop for what std::atomic_ref has no fetch_ operation for
  auto a = atomic_at(p);
  T old = a.load(std::memory_order_relaxed);
  while (!a.compare_exchange_weak(old, op(old), std::memory_order_relaxed)) {
  }
  return old;
}
}  // namespace gridsph_emu::detail

// Threads of a block run one after another, so a barrier cannot be honoured: stop loudly.
inline void __syncthreads() { gridsph_emu::detail::unsupported_in_kernel("__syncthreads()"); }

// ---- atomics: the overloads CUDA has, relaxed as CUDA's are, each returning the old value ------
#define GRIDSPH_EMU_ATOMIC_FETCH(fn, op, T) \
  inline T fn(T* address, T val) { return gridsph_emu::detail::atomic_at(address).op(val, std::memory_order_relaxed); }
#define GRIDSPH_EMU_ATOMIC_CAS_OP(fn, T, expr)                                   \
  inline T fn(T* address, T val) {                                                 \
    return gridsph_emu::detail::atomic_update(address, [val](T old) { return expr; }); \
  }

GRIDSPH_EMU_ATOMIC_FETCH(atomicAdd, fetch_add, int)
GRIDSPH_EMU_ATOMIC_FETCH(atomicAdd, fetch_add, unsigned int)
GRIDSPH_EMU_ATOMIC_FETCH(atomicAdd, fetch_add, unsigned long long)
GRIDSPH_EMU_ATOMIC_FETCH(atomicAdd, fetch_add, float)
GRIDSPH_EMU_ATOMIC_FETCH(atomicAdd, fetch_add, double)
GRIDSPH_EMU_ATOMIC_FETCH(atomicSub, fetch_sub, int)
GRIDSPH_EMU_ATOMIC_FETCH(atomicSub, fetch_sub, unsigned int)
GRIDSPH_EMU_ATOMIC_FETCH(atomicAnd, fetch_and, int)
GRIDSPH_EMU_ATOMIC_FETCH(atomicAnd, fetch_and, unsigned int)
GRIDSPH_EMU_ATOMIC_FETCH(atomicAnd, fetch_and, unsigned long long)
GRIDSPH_EMU_ATOMIC_FETCH(atomicOr, fetch_or, int)
GRIDSPH_EMU_ATOMIC_FETCH(atomicOr, fetch_or, unsigned int)
GRIDSPH_EMU_ATOMIC_FETCH(atomicOr, fetch_or, unsigned long long)
GRIDSPH_EMU_ATOMIC_FETCH(atomicXor, fetch_xor, int)
GRIDSPH_EMU_ATOMIC_FETCH(atomicXor, fetch_xor, unsigned int)
GRIDSPH_EMU_ATOMIC_FETCH(atomicXor, fetch_xor, unsigned long long)
GRIDSPH_EMU_ATOMIC_CAS_OP(atomicMax, int, val > old ? val : old)
GRIDSPH_EMU_ATOMIC_CAS_OP(atomicMax, unsigned int, val > old ? val : old)
GRIDSPH_EMU_ATOMIC_CAS_OP(atomicMax, long long, val > old ? val : old)
GRIDSPH_EMU_ATOMIC_CAS_OP(atomicMax, unsigned long long, val > old ? val : old)
GRIDSPH_EMU_ATOMIC_CAS_OP(atomicMin, int, val < old ? val : old)
GRIDSPH_EMU_ATOMIC_CAS_OP(atomicMin, unsigned int, val < old ? val : old)
GRIDSPH_EMU_ATOMIC_CAS_OP(atomicMin, long long, val < old ? val : old)
GRIDSPH_EMU_ATOMIC_CAS_OP(atomicMin, unsigned long long, val < old ? val : old)
// atomicInc/atomicDec wrap as CUDA documents: ((old >= val) ? 0 : old + 1), and
// (((old == 0) || (old > val)) ? val : old - 1).
GRIDSPH_EMU_ATOMIC_CAS_OP(atomicInc, unsigned int, old >= val ? 0u : old + 1u)
GRIDSPH_EMU_ATOMIC_CAS_OP(atomicDec, unsigned int, (old == 0u || old > val) ? val : old - 1u)
#undef GRIDSPH_EMU_ATOMIC_FETCH
#undef GRIDSPH_EMU_ATOMIC_CAS_OP

#define GRIDSPH_EMU_ATOMIC_EXCH(T) \
  inline T atomicExch(T* address, T val) { return gridsph_emu::detail::atomic_at(address).exchange(val, std::memory_order_relaxed); }
GRIDSPH_EMU_ATOMIC_EXCH(int)
GRIDSPH_EMU_ATOMIC_EXCH(unsigned int)
GRIDSPH_EMU_ATOMIC_EXCH(unsigned long long)
GRIDSPH_EMU_ATOMIC_EXCH(float)
#undef GRIDSPH_EMU_ATOMIC_EXCH

#define GRIDSPH_EMU_ATOMIC_CAS(T)                                                  \
  inline T atomicCAS(T* address, T compare, T val) {                               \
    gridsph_emu::detail::atomic_at(address).compare_exchange_strong(compare, val, std::memory_order_relaxed); \
    return compare; /* the old value: unchanged on success, loaded on failure */   \
  }
GRIDSPH_EMU_ATOMIC_CAS(int)
GRIDSPH_EMU_ATOMIC_CAS(unsigned int)
GRIDSPH_EMU_ATOMIC_CAS(unsigned long long)
#undef GRIDSPH_EMU_ATOMIC_CAS
