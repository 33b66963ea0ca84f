// The CUDA runtime calls of the emulated device: one device, its memory, copies and fills
// checked against the kinds of memory the copy direction names.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "device_state.hpp"

namespace gridsph_emu::detail {
namespace {

constexpr std::uint64_t kDefaultSeed = 0x6772696473706831ull;  // fixed: runs are reproducible

std::uint64_t initial_seed() {
  const char* s = std::getenv("GRIDSPH_EMU_SEED");
  if (s == nullptr || *s == '\0') return kDefaultSeed;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s, &end, 0);
  if (*end != '\0') {
    std::fprintf(stderr, "gridsph emulated CUDA: GRIDSPH_EMU_SEED='%s' is not a number; using the default seed\n", s);
    return kDefaultSeed;
  }
  return v;
}

const char* kind_name(cudaMemcpyKind k) {
  switch (k) {
    case cudaMemcpyHostToHost: return "cudaMemcpyHostToHost";
    case cudaMemcpyHostToDevice: return "cudaMemcpyHostToDevice";
    case cudaMemcpyDeviceToHost: return "cudaMemcpyDeviceToHost";
    case cudaMemcpyDeviceToDevice: return "cudaMemcpyDeviceToDevice";
    case cudaMemcpyDefault: return "cudaMemcpyDefault";
  }
  return "an unknown cudaMemcpyKind";
}

enum class Side { device, host, any };

// One pointer of a copy or fill: inside one live allocation if it is in one, of the kind `side`
// asks for, and mapped host memory of this process otherwise. Real CUDA answers a pointer that
// does not fit the direction with cudaErrorInvalidValue, so this does too.
cudaError_t check_operand(const char* op, const char* role, const void* ptr, size_t count, Side side, bool write,
                          const char* needs, Allocation*& out) {
  const auto p = reinterpret_cast<uintptr_t>(ptr);
  Allocation* a = find_allocation(p);
  out = a;
  if (a != nullptr) {
    if (const cudaError_t e = check_inside(op, role, ptr, count); e != cudaSuccess) return e;
    if (side == Side::host && a->kind == MemKind::device)
      return fail(cudaErrorInvalidValue, op, "%s = %p is device memory (the allocation of %zu bytes at %p), but %s",
                  role, ptr, a->bytes, reinterpret_cast<void*>(a->base), needs);
    if (side == Side::device && a->kind == MemKind::pinned)
      return fail(cudaErrorInvalidValue, op, "%s = %p is pinned host memory (from cudaMallocHost), but %s", role, ptr,
                  needs);
    return cudaSuccess;
  }
  if (side == Side::device)
    return fail(cudaErrorInvalidValue, op, "%s = %p is %s, not device memory, but %s", role, ptr,
                host_range_mapped(p, 1, false) ? "host memory" : "no mapped memory", needs);
  if (ptr == nullptr || !host_range_mapped(p, count, write))
    return fail(cudaErrorInvalidValue, op, "%s: %zu bytes at %p are not %s host memory of this process", role, count,
                ptr, write ? "writable" : "readable");
  return cudaSuccess;
}

cudaError_t copy(const char* op, void* dst, const void* src, size_t count, cudaMemcpyKind kind, cudaStream_t stream) {
  refuse_in_kernel(op);
  Device& d = device();
  std::lock_guard lock(d.mutex);
  if (kind < cudaMemcpyHostToHost || kind > cudaMemcpyDefault)
    return fail(cudaErrorInvalidMemcpyDirection, op, "kind = %d is not a cudaMemcpyKind", int(kind));
  if (const cudaError_t e = check_stream(op, stream); e != cudaSuccess) return e;
  if (count == 0) return cudaSuccess;
  const bool dst_dev = kind == cudaMemcpyHostToDevice || kind == cudaMemcpyDeviceToDevice;
  const bool src_dev = kind == cudaMemcpyDeviceToHost || kind == cudaMemcpyDeviceToDevice;
  const auto side = [kind](bool dev) { return kind == cudaMemcpyDefault ? Side::any : dev ? Side::device : Side::host; };
  char dst_needs[96], src_needs[96];
  std::snprintf(dst_needs, sizeof dst_needs, "%s copies to %s memory", kind_name(kind), dst_dev ? "device" : "host");
  std::snprintf(src_needs, sizeof src_needs, "%s copies from %s memory", kind_name(kind), src_dev ? "device" : "host");
  Allocation *da = nullptr, *sa = nullptr;
  if (const cudaError_t e = check_operand(op, "dst", dst, count, side(dst_dev), true, dst_needs, da); e != cudaSuccess)
    return e;
  if (const cudaError_t e = check_operand(op, "src", src, count, side(src_dev), false, src_needs, sa); e != cudaSuccess)
    return e;
  const auto pd = reinterpret_cast<uintptr_t>(dst), ps = reinterpret_cast<uintptr_t>(src);
  if (pd < ps + count && ps < pd + count)
    return fail(cudaErrorInvalidValue, op, "dst %p and src %p overlap in a copy of %zu bytes", dst, src, count);
  Window open(da, sa);
  std::memcpy(dst, src, count);
  d.stats.bytes_copied += count;
  return cudaSuccess;
}

cudaError_t fill(const char* op, void* dst, int value, size_t count, cudaStream_t stream) {
  refuse_in_kernel(op);
  Device& d = device();
  std::lock_guard lock(d.mutex);
  if (const cudaError_t e = check_stream(op, stream); e != cudaSuccess) return e;
  if (count == 0) return cudaSuccess;
  Allocation* a = nullptr;
  if (const cudaError_t e = check_operand(op, "devPtr", dst, count, Side::device, true, "it fills device memory", a);
      e != cudaSuccess)
    return e;
  Window open(a, nullptr);
  std::memset(dst, value, count);
  return cudaSuccess;
}

bool protection_wanted() {
  const char* s = std::getenv("GRIDSPH_EMU_PROTECT");
  return s == nullptr || std::strcmp(s, "0") != 0;
}

}  // namespace

Device::Device() : seed(initial_seed()), protect_host(protection_wanted()) {}

Device& device() {
  static Device* d = new Device();
  return *d;
}

}  // namespace gridsph_emu::detail

namespace gridsph_emu {
void set_seed(std::uint64_t s) { detail::device().seed.store(s); }
std::uint64_t seed() { return detail::device().seed.load(); }
Stats stats() {
  auto& d = detail::device();
  std::lock_guard lock(d.mutex);
  return d.stats;
}
}  // namespace gridsph_emu

using gridsph_emu::detail::Device;
using gridsph_emu::detail::device;
using gridsph_emu::detail::fail;
using gridsph_emu::detail::MemKind;

// ---- device management ------------------------------------------------------------------------

cudaError_t cudaGetDeviceCount(int* count) {
  if (count == nullptr) return fail(cudaErrorInvalidValue, "cudaGetDeviceCount", "count is null");
  *count = 1;
  return cudaSuccess;
}

cudaError_t cudaGetDevice(int* dev) {
  if (dev == nullptr) return fail(cudaErrorInvalidValue, "cudaGetDevice", "device is null");
  *dev = 0;
  return cudaSuccess;
}

cudaError_t cudaSetDevice(int dev) {
  if (dev != 0) return fail(cudaErrorInvalidDevice, "cudaSetDevice", "device %d: the emulation has device 0 only", dev);
  return cudaSuccess;
}

cudaError_t cudaGetDeviceProperties(cudaDeviceProp* prop, int dev) {
  if (prop == nullptr) return fail(cudaErrorInvalidValue, "cudaGetDeviceProperties", "prop is null");
  if (dev != 0)
    return fail(cudaErrorInvalidDevice, "cudaGetDeviceProperties", "device %d: the emulation has device 0 only", dev);
  namespace d = gridsph_emu::detail;
  *prop = cudaDeviceProp{};
  std::snprintf(prop->name, sizeof prop->name, "gridsph emulated device");
  prop->totalGlobalMem = d::kTotalGlobalMem;
  prop->sharedMemPerBlock = 48 * 1024;
  prop->regsPerBlock = 65536;
  prop->warpSize = warpSize;
  prop->maxThreadsPerBlock = int(d::kMaxThreadsPerBlock);
  for (int i = 0; i < 3; ++i) {
    prop->maxThreadsDim[i] = int(d::kMaxBlockDim[i]);
    prop->maxGridSize[i] = int(d::kMaxGridDim[i]);
  }
  prop->totalConstMem = 64 * 1024;
  prop->major = 9;  // an H100's compute capability, for code that picks paths by it
  prop->minor = 0;
  prop->multiProcessorCount = 132;
  prop->l2CacheSize = 50 * 1024 * 1024;
  prop->maxThreadsPerMultiProcessor = 2048;
  prop->memoryBusWidth = 5120;
  prop->unifiedAddressing = 1;
  prop->concurrentKernels = 1;
  prop->asyncEngineCount = 3;
  return cudaSuccess;
}

cudaError_t cudaDeviceSynchronize() { return cudaSuccess; }  // all work is done when its call returns

cudaError_t cudaMemGetInfo(size_t* free_bytes, size_t* total) {
  if (free_bytes == nullptr || total == nullptr) return fail(cudaErrorInvalidValue, "cudaMemGetInfo", "a pointer is null");
  Device& d = device();
  std::lock_guard lock(d.mutex);
  *total = gridsph_emu::detail::kTotalGlobalMem;
  *free_bytes = *total - d.stats.device_bytes_live;
  return cudaSuccess;
}

// ---- memory -----------------------------------------------------------------------------------

cudaError_t cudaMalloc(void** devPtr, size_t size) {
  gridsph_emu::detail::refuse_in_kernel("cudaMalloc");
  std::lock_guard lock(device().mutex);
  return gridsph_emu::detail::allocate("cudaMalloc", devPtr, size, MemKind::device);
}

cudaError_t cudaFree(void* devPtr) {
  gridsph_emu::detail::refuse_in_kernel("cudaFree");
  std::lock_guard lock(device().mutex);
  return gridsph_emu::detail::release("cudaFree", devPtr, MemKind::device);
}

cudaError_t cudaMallocHost(void** ptr, size_t size) {
  gridsph_emu::detail::refuse_in_kernel("cudaMallocHost");
  std::lock_guard lock(device().mutex);
  return gridsph_emu::detail::allocate("cudaMallocHost", ptr, size, MemKind::pinned);
}

cudaError_t cudaFreeHost(void* ptr) {
  gridsph_emu::detail::refuse_in_kernel("cudaFreeHost");
  std::lock_guard lock(device().mutex);
  return gridsph_emu::detail::release("cudaFreeHost", ptr, MemKind::pinned);
}

cudaError_t cudaMemcpy(void* dst, const void* src, size_t count, cudaMemcpyKind kind) {
  return gridsph_emu::detail::copy("cudaMemcpy", dst, src, count, kind, nullptr);
}

cudaError_t cudaMemcpyAsync(void* dst, const void* src, size_t count, cudaMemcpyKind kind, cudaStream_t stream) {
  return gridsph_emu::detail::copy("cudaMemcpyAsync", dst, src, count, kind, stream);
}

cudaError_t cudaMemset(void* devPtr, int value, size_t count) {
  return gridsph_emu::detail::fill("cudaMemset", devPtr, value, count, nullptr);
}

cudaError_t cudaMemsetAsync(void* devPtr, int value, size_t count, cudaStream_t stream) {
  return gridsph_emu::detail::fill("cudaMemsetAsync", devPtr, value, count, stream);
}

cudaError_t cudaPointerGetAttributes(cudaPointerAttributes* attributes, const void* ptr) {
  if (attributes == nullptr) return fail(cudaErrorInvalidValue, "cudaPointerGetAttributes", "attributes is null");
  std::lock_guard lock(device().mutex);
  *attributes = cudaPointerAttributes{};
  const auto* a = gridsph_emu::detail::find_allocation(reinterpret_cast<uintptr_t>(ptr));
  void* p = const_cast<void*>(ptr);
  if (a == nullptr || a->freed) {  // as CUDA 11 and later: success, unregistered
    attributes->type = cudaMemoryTypeUnregistered;
    attributes->device = -2;
  } else if (a->kind == MemKind::device) {
    attributes->type = cudaMemoryTypeDevice;
    attributes->devicePointer = p;
  } else {
    attributes->type = cudaMemoryTypeHost;
    attributes->devicePointer = p;  // pinned memory is mapped for the device too (unified addressing)
    attributes->hostPointer = p;
  }
  return cudaSuccess;
}
