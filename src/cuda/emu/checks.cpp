// The argument checks of the emulated library calls (CUB stand-ins): ranges inside allocations,
// no overlap with what is written, the temporary-storage protocol, live streams.
#include <mutex>

#include "device_state.hpp"

namespace gridsph_emu::detail {
namespace {

const char* kind_name(const Allocation& a) { return a.kind == MemKind::device ? "device" : "pinned"; }

bool overlap(const Range& a, const Range& b) {
  const auto pa = reinterpret_cast<uintptr_t>(a.ptr), pb = reinterpret_cast<uintptr_t>(b.ptr);
  return pa < pb + b.bytes && pb < pa + a.bytes;
}

}  // namespace

cudaError_t check_inside(const char* op, const char* what, const void* ptr, size_t bytes) {
  const auto p = reinterpret_cast<uintptr_t>(ptr);
  if (ptr == nullptr) return fail(cudaErrorInvalidValue, op, "%s is null", what);
  const Allocation* a = find_allocation(p);
  if (a == nullptr)
    return fail(cudaErrorInvalidValue, op, "%s = %p is %s, not memory from cudaMalloc or cudaMallocHost", what, ptr,
                host_range_mapped(p, 1, false) ? "host memory" : "no mapped memory");
  if (a->freed)
    return fail(cudaErrorInvalidValue, op, "%s = %p points into the freed %s allocation of %zu bytes at %p", what, ptr,
                kind_name(*a), a->bytes, reinterpret_cast<void*>(a->base));
  if (p < a->base)
    return fail(cudaErrorInvalidValue, op, "%s = %p starts %zu bytes before the %s allocation of %zu bytes at %p",
                what, ptr, size_t(a->base - p), kind_name(*a), a->bytes, reinterpret_cast<void*>(a->base));
  if (p + bytes > a->base + a->bytes)
    return fail(cudaErrorInvalidValue, op,
                "%s: %zu bytes at %p run %zu bytes past the end of the %s allocation of %zu bytes at %p", what, bytes,
                ptr, size_t(p + bytes - (a->base + a->bytes)), kind_name(*a), a->bytes,
                reinterpret_cast<void*>(a->base));
  return cudaSuccess;
}

cudaError_t check_ranges(const char* op, const Range* r, size_t n) {
  std::lock_guard lock(device().mutex);
  for (size_t i = 0; i < n; ++i)
    if (r[i].bytes > 0)
      if (const cudaError_t e = check_inside(op, r[i].what, r[i].ptr, r[i].bytes); e != cudaSuccess) return e;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      if (r[i].bytes > 0 && r[j].bytes > 0 && (r[i].written || r[j].written) && overlap(r[i], r[j]))
        return fail(cudaErrorInvalidValue, op, "%s (%zu bytes at %p) overlaps %s (%zu bytes at %p)", r[i].what,
                    r[i].bytes, r[i].ptr, r[j].what, r[j].bytes, r[j].ptr);
  return cudaSuccess;
}

cudaError_t check_temp(const char* op, const void* temp, size_t given, size_t needed) {
  std::lock_guard lock(device().mutex);
  if (given < needed)
    return fail(cudaErrorInvalidValue, op,
                "temp_storage_bytes = %zu is less than the %zu bytes this call needs (ask with d_temp_storage = null)",
                given, needed);
  const Allocation* a = find_allocation(reinterpret_cast<uintptr_t>(temp));
  if (a == nullptr || a->freed || a->kind != MemKind::device)
    return fail(cudaErrorInvalidValue, op, "d_temp_storage = %p is not %smemory from cudaMalloc", temp,
                a && a->freed ? "live " : "");
  return check_inside(op, "d_temp_storage", temp, given);
}

cudaError_t check_stream(const char* op, cudaStream_t s) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  if (s == nullptr || s == cudaStreamLegacy || s == cudaStreamPerThread || d.streams.count(s)) return cudaSuccess;
  return fail(cudaErrorInvalidResourceHandle, op, "stream %p is not a live stream (never created, or destroyed)",
              static_cast<void*>(s));
}

}  // namespace gridsph_emu::detail
