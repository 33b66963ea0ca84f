#pragma once
// Internal: the process-wide state of the emulated CUDA device and the helpers the runtime's
// source files share. Not installed with the stand-in headers.
#include <cuda_runtime.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <vector>

#include "gridsph_emu/checks.hpp"

struct CUstream_st {
  unsigned flags = 0;
};
struct CUevent_st {
  unsigned flags = 0;
  bool recorded = false;
  std::chrono::steady_clock::time_point time{};
};

namespace gridsph_emu::detail {

enum class MemKind { device, pinned };

// One cudaMalloc / cudaMallocHost: its own mapping of whole pages, the data right-aligned (to 256
// bytes, CUDA's alignment) against a trailing guard page that is never accessible, so a read or
// write just past the end faults. The bytes between the pages' edges and the data are canaries.
// A device allocation's data pages are accessible only while `open`: during the emulation's own
// work on it, never while host code runs.
struct Allocation {
  uintptr_t map = 0;      // start of the mapping
  size_t map_bytes = 0;   // data pages + guard page
  uintptr_t base = 0;     // what the allocation call returned
  size_t bytes = 0;       // what was asked for
  MemKind kind = MemKind::device;
  bool freed = false;     // in quarantine: the whole mapping inaccessible, pages released
  std::atomic<bool> open{false};  // set by kernel threads too (the fault handler)
  uintptr_t guard() const;  // start of the guard page = end of the data pages
};

// Limits of the emulated device, as an H100's.
constexpr size_t kTotalGlobalMem = size_t(80) << 30;
constexpr unsigned kMaxThreadsPerBlock = 1024;
constexpr unsigned kMaxBlockDim[3] = {1024, 1024, 64};
constexpr unsigned kMaxGridDim[3] = {2147483647u, 65535u, 65535u};

// Everything below is guarded by `mutex`, held by one emulated operation at a time (a kernel, a
// copy, a CUB call), as the device's one in-order queue would run them. Recursive, so a CUB call
// holding the device can still run the checks.
struct Device {
  std::recursive_mutex mutex;
  std::map<uintptr_t, Allocation> allocs;  // by mapping start: live and quarantined
  std::vector<Allocation*> live;           // the live ones, for the checks after each operation
  std::deque<uintptr_t> quarantine;        // freed mappings, oldest first
  size_t quarantine_bytes = 0;
  int access_depth = 0;                    // DeviceAccess nesting
  std::set<CUstream_st*> streams;
  std::set<CUevent_st*> events;
  Stats stats;
  std::atomic<std::uint64_t> seed;
  // Device pages closed to host code outside the emulation's work; GRIDSPH_EMU_PROTECT=0 leaves
  // them open (faster: no mprotect per operation; host access to device memory goes unnoticed).
  const bool protect_host;
  Device();
};

// The one Device, created on first use and never destroyed, so static destructors that free
// device memory at exit still find it.
Device& device();

// ---- allocations (memory.cpp); the mutex must be held ----------------------------------------
// The allocation whose mapping (guard page included) contains `p`, live or freed, or null.
Allocation* find_allocation(uintptr_t p);
cudaError_t allocate(const char* op, void** out, size_t bytes, MemKind kind);
cudaError_t release(const char* op, void* p, MemKind kind);
// Makes a live device allocation's data pages accessible until check_and_close() (pinned ones
// always are). Async-signal-safe: the fault handler calls it for device work that reaches an allocation
// nobody opened for it.
void open_allocation(Allocation& a);
// After an operation: aborts with a message if a canary of an open device allocation or of a
// pinned one was overwritten (`who` names the operation), then closes the open allocations.
void check_and_close(const char* who);

// Whether this thread is doing the emulated device's work (a kernel, a CUB algorithm): its faults
// on closed device allocations open them instead of reporting host access.
inline thread_local bool t_device_work = false;

// [ptr, ptr + bytes) lies inside one live allocation (checks.cpp); `what` names it in the message.
cudaError_t check_inside(const char* op, const char* what, const void* ptr, size_t bytes);

// ---- host memory (host_maps.cpp); the mutex must be held -------------------------------------
// Whether [p, p + bytes) lies in mappings of this process that are readable (or writable, when
// `write`), going by /proc/self/maps. Ranges the sanitizers' shadow memory covers do not count.
bool host_range_mapped(uintptr_t p, size_t bytes, bool write);

// ---- messages and the last error (errors.cpp) -------------------------------------------------
void set_last_error(cudaError_t e);
// Aborts if called from a kernel (the emulated device has no dynamic parallelism or device-side
// runtime); `op` names the runtime call.
void refuse_in_kernel(const char* op);

// Makes the data pages of up to two allocations accessible for one copy or fill, and closes
// what it opened (memory.cpp). The mutex must be held.
class Window {
 public:
  Window(Allocation* a, Allocation* b);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

 private:
  Allocation* opened_[2] = {nullptr, nullptr};
};

// The SIGSEGV handler (signal.cpp): installed with the first allocation.
void install_fault_handler();

}  // namespace gridsph_emu::detail
