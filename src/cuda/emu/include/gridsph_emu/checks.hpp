#pragma once
// The runtime's checks and device access, for the emulated library calls (the CUB stand-ins),
// which run on the host and must obey the same rules as a kernel.
#include <cstddef>

#include "gridsph_emu/runtime_types.hpp"

namespace gridsph_emu::detail {

// Prints "gridsph emulated CUDA: <op>: <message>" to stderr, records `e` as the calling thread's
// last error, and returns it.
cudaError_t fail(cudaError_t e, const char* op, const char* fmt, ...) __attribute__((format(printf, 3, 4)));

// A byte range an operation reads or writes.
struct Range {
  const char* what;
  const void* ptr;
  size_t bytes;
  bool written;
};

// Each non-empty range lies inside one live allocation of the emulated device (cudaMalloc or
// cudaMallocHost), and no written range overlaps another range.
cudaError_t check_ranges(const char* op, const Range* ranges, size_t n);

// The second call of CUB's two-phase protocol: `temp` points into a cudaMalloc allocation that
// holds `given` bytes from there, and `given` >= `needed` (what the first call reported).
cudaError_t check_temp(const char* op, const void* temp, size_t given, size_t needed);

// `s` is the default stream (null) or a live stream.
cudaError_t check_stream(const char* op, cudaStream_t s);

// While alive: this thread holds the emulated device (one operation at a time, as the device's
// single in-order queue) and may touch device memory: the allocations of `ranges` are opened at
// once, any other one when first touched. Afterwards canaries are checked (messages name `op`)
// and device memory is closed to host code again.
class DeviceAccess {
 public:
  DeviceAccess(const char* op, const Range* ranges, size_t n);
  ~DeviceAccess();
  DeviceAccess(const DeviceAccess&) = delete;
  DeviceAccess& operator=(const DeviceAccess&) = delete;

 private:
  const char* op_;
};

}  // namespace gridsph_emu::detail
