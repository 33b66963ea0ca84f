// Kernel launches on the emulated device: CUDA's configuration limits, the host-pointer scan of
// the arguments, and the grid run with OpenMP over blocks in a seeded, shuffled order.
#include <cstdio>
#include <mutex>

#include "device_state.hpp"
#include "shuffle.hpp"

namespace gridsph_emu::detail {
namespace {

cudaError_t check_config(const char* op, dim3 g, dim3 b, size_t shared_bytes) {
  char why[160] = "";
  const std::uint64_t threads = std::uint64_t(b.x) * b.y * b.z;
  if (g.x == 0 || g.y == 0 || g.z == 0) std::snprintf(why, sizeof why, "a grid dimension is 0");
  else if (b.x == 0 || b.y == 0 || b.z == 0) std::snprintf(why, sizeof why, "a block dimension is 0");
  else if (threads > kMaxThreadsPerBlock)
    std::snprintf(why, sizeof why, "%llu threads per block, more than %u", (unsigned long long)threads,
                  kMaxThreadsPerBlock);
  else if (b.x > kMaxBlockDim[0] || b.y > kMaxBlockDim[1] || b.z > kMaxBlockDim[2])
    std::snprintf(why, sizeof why, "the block exceeds (%u, %u, %u)", kMaxBlockDim[0], kMaxBlockDim[1], kMaxBlockDim[2]);
  else if (g.x > kMaxGridDim[0] || g.y > kMaxGridDim[1] || g.z > kMaxGridDim[2])
    std::snprintf(why, sizeof why, "the grid exceeds (%u, %u, %u)", kMaxGridDim[0], kMaxGridDim[1], kMaxGridDim[2]);
  else if (shared_bytes != 0)
    std::snprintf(why, sizeof why, "dynamic shared memory is not supported by the emulated device");
  if (why[0] == '\0') return cudaSuccess;
  return fail(cudaErrorInvalidConfiguration, op, "grid (%u, %u, %u), block (%u, %u, %u), %zu bytes of shared memory: %s",
              g.x, g.y, g.z, b.x, b.y, b.z, shared_bytes, why);
}

// A word that is an address inside a mapping of this process, but in no allocation of the
// device, is a host pointer: the GPU would fault on it (or read garbage).
cudaError_t check_args(const char* op, const ArgWord* words, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    const std::uint64_t v = words[i].value;
    if (v < 65536 || v >= (std::uint64_t(1) << 57)) continue;  // below mmap_min_addr, above user space
    void* p = reinterpret_cast<void*>(uintptr_t(v));
    if (const Allocation* a = find_allocation(uintptr_t(v))) {
      if (!a->freed) continue;
      return fail(cudaErrorInvalidValue, op,
                  "argument %u (bytes %u..%u of it) holds %p, inside the freed %s allocation of %zu bytes at %p",
                  words[i].arg + 1, words[i].offset, words[i].offset + 7, p,
                  a->kind == MemKind::device ? "device" : "pinned", a->bytes, reinterpret_cast<void*>(a->base));
    }
    if (host_range_mapped(uintptr_t(v), 1, false))
      return fail(cudaErrorInvalidValue, op,
                  "argument %u (bytes %u..%u of it) holds %p, an address of host memory, not of memory from "
                  "cudaMalloc or cudaMallocHost: a kernel cannot use it",
                  words[i].arg + 1, words[i].offset, words[i].offset + 7, p);
  }
  return cudaSuccess;
}

// Grids this small run on the calling thread: starting and joining a parallel region costs more
// than it saves, and on a loaded CI machine (threads waiting for a core) far more.
constexpr std::uint64_t kMinParallelThreads = 4096;

void run_grid(const char* name, dim3 grid, dim3 block, std::uint64_t seed, void (*body)(const void*),
              const void* ctx) {
  const std::uint64_t nblocks = std::uint64_t(grid.x) * grid.y * grid.z;
  const unsigned nthreads = block.x * block.y * block.z;
  const Shuffle block_order(nblocks, splitmix64(seed));
  const bool parallel = nblocks > 1 && nblocks * nthreads >= kMinParallelThreads;
#pragma omp parallel if (parallel)
  {
    t_kernel = name;
    t_device_work = true;
    gridDim = grid;
    blockDim = block;
#pragma omp for schedule(dynamic)
    for (long long k = 0; k < static_cast<long long>(nblocks); ++k) {
      const std::uint64_t b = block_order(std::uint64_t(k));
      blockIdx = uint3{unsigned(b % grid.x), unsigned(b / grid.x % grid.y), unsigned(b / grid.x / grid.y)};
      // Each block its own order of threads, from the seed and the block.
      const Shuffle thread_order(nthreads, splitmix64(seed ^ splitmix64(b + 1)));
      for (unsigned t = 0; t < nthreads; ++t) {
        const unsigned u = unsigned(thread_order(t));
        threadIdx = uint3{u % block.x, u / block.x % block.y, u / block.x / block.y};
        body(ctx);
      }
    }
    t_device_work = false;
    t_kernel = nullptr;
  }
}

// The device allocations the arguments point into: opened before the grid runs, so the kernel
// threads do not each fault their way in (others it reaches are opened on demand).
void open_referenced(const ArgWord* words, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (words[i].value >= 65536)
      if (Allocation* a = find_allocation(uintptr_t(words[i].value))) open_allocation(*a);
}

}  // namespace

cudaError_t launch_erased(const char* name, dim3 grid, dim3 block, size_t shared_bytes, cudaStream_t stream,
                          const ArgWord* words, size_t nwords, void (*thread_body)(const void*), const void* ctx) {
  refuse_in_kernel("a kernel launch");
  if (name == nullptr) name = "(unnamed)";
  char op[256];
  std::snprintf(op, sizeof op, "launch of kernel %s", name);
  if (const cudaError_t e = check_config(op, grid, block, shared_bytes); e != cudaSuccess) return e;
  Device& d = device();
  std::lock_guard lock(d.mutex);
  if (const cudaError_t e = check_stream(op, stream); e != cudaSuccess) return e;
  if (const cudaError_t e = check_args(op, words, nwords); e != cudaSuccess) return e;
  open_referenced(words, nwords);
  run_grid(name, grid, block, d.seed.load(), thread_body, ctx);
  char after[300];
  std::snprintf(after, sizeof after, "after kernel %s", name);
  check_and_close(after);
  ++d.stats.launches;
  return cudaSuccess;
}

}  // namespace gridsph_emu::detail
