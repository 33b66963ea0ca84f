// Allocations of the emulated device: each its own mapping, device pages inaccessible to host code
// except while the emulation itself works on them, freed mappings kept inaccessible for a while.
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "device_state.hpp"

namespace gridsph_emu::detail {
namespace {

constexpr unsigned char kFill = 0xff;    // fresh memory: NaN as float and double, -1 as integers
constexpr unsigned char kCanary = 0xa5;  // the slack between the pages' edges and the data
// Freed mappings stay reserved and inaccessible, so a stale pointer faults instead of reaching
// whatever is mapped there next. Their pages are released, so this costs address space only.
constexpr size_t kQuarantineMaxBytes = size_t(4) << 30;
constexpr size_t kQuarantineMaxCount = 4096;

size_t page_size() {
  static const size_t p = size_t(sysconf(_SC_PAGESIZE));
  return p;
}
size_t round_up(size_t v, size_t a) { return (v + a - 1) / a * a; }

void protect(uintptr_t p, size_t n, int prot) {
  if (n == 0 || mprotect(reinterpret_cast<void*>(p), n, prot) == 0) return;
  std::fprintf(stderr, "gridsph emulated CUDA: mprotect(%p, %zu) failed: %s\n", reinterpret_cast<void*>(p), n,
               std::strerror(errno));
  std::abort();
}

const char* kind_name(MemKind k) { return k == MemKind::device ? "device" : "pinned"; }

// The first byte in [p, end) that is not the canary, or 0. Whole words where aligned: this runs
// over every allocation after every kernel.
uintptr_t first_changed(uintptr_t p, uintptr_t end) {
  constexpr std::uint64_t word = 0x0101010101010101ull * kCanary;
  for (; p < end && p % 8 != 0; ++p)
    if (*reinterpret_cast<const unsigned char*>(p) != kCanary) return p;
  for (; p + 8 <= end; p += 8)
    if (*reinterpret_cast<const std::uint64_t*>(p) != word) break;
  for (; p < end; ++p)
    if (*reinterpret_cast<const unsigned char*>(p) != kCanary) return p;
  return 0;
}

// The first changed canary byte of `a` (whose pages must be accessible), or 0 when intact.
uintptr_t changed_canary(const Allocation& a) {
  if (const uintptr_t at = first_changed(a.map, a.base)) return at;
  return first_changed(a.base + a.bytes, a.guard());
}

[[noreturn]] void report_canary(const char* who, const Allocation& a, uintptr_t at) {
  const bool past = at >= a.base + a.bytes;
  std::fprintf(stderr,
               "gridsph emulated CUDA: %s: the byte at %p, %zu bytes %s the %s allocation of %zu bytes at %p, was "
               "overwritten (an out-of-bounds write)\n",
               who, reinterpret_cast<void*>(at), past ? size_t(at - (a.base + a.bytes)) : size_t(a.base - at),
               past ? "past the end of" : "before the start of", kind_name(a.kind), a.bytes,
               reinterpret_cast<void*>(a.base));
  std::abort();
}

void evict_quarantine(Device& d) {
  while (!d.quarantine.empty() &&
         (d.quarantine.size() > kQuarantineMaxCount || d.quarantine_bytes > kQuarantineMaxBytes)) {
    const auto it = d.allocs.find(d.quarantine.front());
    d.quarantine.pop_front();
    d.quarantine_bytes -= it->second.map_bytes;
    munmap(reinterpret_cast<void*>(it->second.map), it->second.map_bytes);
    d.allocs.erase(it);
  }
}

}  // namespace

uintptr_t Allocation::guard() const { return map + map_bytes - page_size(); }

Allocation* find_allocation(uintptr_t p) {
  auto& m = device().allocs;
  auto it = m.upper_bound(p);
  if (it == m.begin()) return nullptr;
  --it;
  return p < it->second.map + it->second.map_bytes ? &it->second : nullptr;
}

// `open` also marks the allocation for the canary check after the operation, so it is kept when
// protection is off (GRIDSPH_EMU_PROTECT=0) and the pages stay accessible anyway.
void open_allocation(Allocation& a) {
  if (a.kind == MemKind::device && !a.freed && !a.open.exchange(true) && device().protect_host)
    protect(a.map, a.guard() - a.map, PROT_READ | PROT_WRITE);
}

namespace {
void close_allocation(Allocation& a) {
  if (a.kind == MemKind::device && a.open.exchange(false) && device().protect_host)
    protect(a.map, a.guard() - a.map, PROT_NONE);
}
}  // namespace

cudaError_t allocate(const char* op, void** out, size_t bytes, MemKind kind) {
  Device& d = device();
  if (out == nullptr) return fail(cudaErrorInvalidValue, op, "the address to store the pointer at is null");
  *out = nullptr;
  if (bytes == 0) return cudaSuccess;  // as CUDA: success and a null pointer
  if (bytes > kTotalGlobalMem ||
      (kind == MemKind::device && d.stats.device_bytes_live + bytes > kTotalGlobalMem))
    return fail(cudaErrorMemoryAllocation, op, "%zu bytes do not fit in the emulated device's %zu bytes (%zu in use)",
                bytes, kTotalGlobalMem, size_t(d.stats.device_bytes_live));
  const size_t page = page_size();
  const size_t data = round_up(bytes, page);
  void* m = mmap(nullptr, data + page, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (m == MAP_FAILED)
    return fail(cudaErrorMemoryAllocation, op, "mapping %zu bytes failed: %s", data + page, std::strerror(errno));

  Allocation& a = d.allocs.try_emplace(reinterpret_cast<uintptr_t>(m)).first->second;
  a.map = reinterpret_cast<uintptr_t>(m);
  a.map_bytes = data + page;
  a.base = a.map + data - round_up(bytes, 256);
  a.bytes = bytes;
  a.kind = kind;
  protect(a.map, data, PROT_READ | PROT_WRITE);
  std::memset(m, kCanary, a.base - a.map);
  std::memset(reinterpret_cast<void*>(a.base), kFill, bytes);
  std::memset(reinterpret_cast<void*>(a.base + bytes), kCanary, a.guard() - (a.base + bytes));
  if (kind == MemKind::device && d.protect_host) protect(a.map, data, PROT_NONE);
  // A distinct flag on the guard page: the kernel never merges it with the data pages when both
  // are inaccessible, so opening and closing the data does not split and merge mappings.
  madvise(reinterpret_cast<void*>(a.guard()), page, MADV_DONTDUMP);
  d.live.push_back(&a);
  install_fault_handler();
  if (kind == MemKind::device) {
    ++d.stats.allocations_live;
    d.stats.device_bytes_live += bytes;
    if (d.stats.device_bytes_live > d.stats.peak_device_bytes) d.stats.peak_device_bytes = d.stats.device_bytes_live;
  } else {
    ++d.stats.pinned_allocations_live;
  }
  *out = reinterpret_cast<void*>(a.base);
  return cudaSuccess;
}

cudaError_t release(const char* op, void* ptr, MemKind kind) {
  if (ptr == nullptr) return cudaSuccess;
  Device& d = device();
  const uintptr_t p = reinterpret_cast<uintptr_t>(ptr);
  Allocation* found = find_allocation(p);
  const char* alloc_call = kind == MemKind::device ? "cudaMalloc" : "cudaMallocHost";
  if (found == nullptr) return fail(cudaErrorInvalidValue, op, "%p is not memory from %s", ptr, alloc_call);
  if (found->freed)
    return fail(cudaErrorInvalidValue, op, "%p was freed already (the %s allocation of %zu bytes at %p): a double free",
                ptr, kind_name(found->kind), found->bytes, reinterpret_cast<void*>(found->base));
  if (found->kind != kind)
    return fail(cudaErrorInvalidValue, op, "%p is %s memory: free it with %s", ptr, kind_name(found->kind),
                found->kind == MemKind::device ? "cudaFree" : "cudaFreeHost");
  if (p != found->base)
    return fail(cudaErrorInvalidValue, op, "%p is not the start of an allocation (the %s allocation of %zu bytes at %p)",
                ptr, kind_name(found->kind), found->bytes, reinterpret_cast<void*>(found->base));

  Allocation& a = *found;
  open_allocation(a);
  if (const uintptr_t at = changed_canary(a)) report_canary(op, a, at);
  protect(a.map, a.map_bytes, PROT_NONE);
  madvise(reinterpret_cast<void*>(a.map), a.map_bytes, MADV_DONTNEED);
  a.open = false;
  a.freed = true;
  for (auto& l : d.live)
    if (l == &a) {
      l = d.live.back();
      d.live.pop_back();
      break;
    }
  if (kind == MemKind::device) {
    --d.stats.allocations_live;
    d.stats.device_bytes_live -= a.bytes;
  } else {
    --d.stats.pinned_allocations_live;
  }
  d.quarantine.push_back(a.map);
  d.quarantine_bytes += a.map_bytes;
  evict_quarantine(d);
  return cudaSuccess;
}

void check_and_close(const char* who) {
  for (Allocation* a : device().live) {
    if (a->kind == MemKind::pinned || a->open)
      if (const uintptr_t at = changed_canary(*a)) report_canary(who, *a, at);
    close_allocation(*a);
  }
}

Window::Window(Allocation* a, Allocation* b) {
  for (Allocation* c : {a, b}) {
    if (c == nullptr || c->kind != MemKind::device || c->open) continue;
    open_allocation(*c);
    opened_[opened_[0] ? 1 : 0] = c;
  }
}

Window::~Window() {
  for (Allocation* o : opened_)
    if (o) close_allocation(*o);
}

DeviceAccess::DeviceAccess(const char* op, const Range* ranges, size_t n) : op_(op) {
  Device& d = device();
  d.mutex.lock();
  if (d.access_depth++ == 0) t_device_work = true;
  for (size_t i = 0; i < n; ++i)
    if (ranges[i].bytes > 0)
      if (Allocation* a = find_allocation(reinterpret_cast<uintptr_t>(ranges[i].ptr))) open_allocation(*a);
}

DeviceAccess::~DeviceAccess() {
  Device& d = device();
  if (--d.access_depth == 0) {
    t_device_work = false;
    check_and_close(op_);
  }
  d.mutex.unlock();
}

}  // namespace gridsph_emu::detail
