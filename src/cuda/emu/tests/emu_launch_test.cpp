// Kernel launches on the emulated device, through the backend's launch helper: coverage of the
// grid, the seeded visiting order, configuration limits, host pointers refused, atomics.
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "cuda/launch.cuh"
#include "emu_test_util.hpp"

using gridsph::cuda_detail::launch;
using namespace gridsph_emu_test;

namespace {

// ---- sample kernels, written as in a .cu file -------------------------------------------------

__global__ void count_visits_kernel(int* visits, int n) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) atomicAdd(&visits[i], 1);
}

// Every thread of a 3-D grid of 3-D blocks marks its own linear id.
__global__ void count_visits_3d_kernel(int* visits) {
  const unsigned bx = blockIdx.x + gridDim.x * (blockIdx.y + gridDim.y * blockIdx.z);
  const unsigned tx = threadIdx.x + blockDim.x * (threadIdx.y + blockDim.y * threadIdx.z);
  atomicAdd(&visits[bx * (blockDim.x * blockDim.y * blockDim.z) + tx], 1);
}

// The order threads run in: each takes the next ticket.
__global__ void ticket_kernel(int* ticket_of, int* next, int n) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) ticket_of[i] = atomicAdd(next, 1);
}

__global__ void square_kernel(const int* __restrict__ in, long long* __restrict__ out, int n) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) out[i] = (long long)in[i] * in[i];
}

// A race: reads a neighbour that another thread may or may not have written yet.
__global__ void racy_shift_kernel(int* a, int n) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i > 0 && i < n) a[i] = a[i - 1] + 1;
}

__global__ void write_one_kernel(int* flag) { *flag = 1; }

struct Span {
  int n;
  int* data;
};

__global__ void span_kernel(Span s) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < s.n) s.data[i] = 7;
}

struct Grid2 {  // packed integers and floats: 8-byte words that are no pointers
  int n[2];
  float lo[2];
  double h;
};

__global__ void grid_kernel(Grid2 g, int* out) { out[0] = g.n[0] + g.n[1] + int(g.lo[0] + g.lo[1] + g.h); }

__global__ void __launch_bounds__(128) atomics_kernel(int* count, int* imax, int* imin, unsigned long long* ull,
                                                      float* fsum, double* dsum, unsigned* cas_count, int n) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  atomicAdd(count, 1);
  atomicMax(imax, i);
  atomicMin(imin, i);
  atomicAdd(ull, 1ull);
  atomicAdd(fsum, 1.0f);
  atomicAdd(dsum, 0.5);
  unsigned old = 0, seen;  // a first guess; a failed atomicCAS returns the actual value
  do {  // an increment built from atomicCAS, as device code without atomicAdd would
    seen = old;
    old = atomicCAS(cas_count, seen, seen + 1u);
  } while (old != seen);
}

// Reaches device memory through pointers stored in device memory, not in its arguments.
__global__ void gather_through_table_kernel(int* const* table, int* out, int n) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) out[i] = table[i][i];
}

std::vector<int> tickets(int blocks, int threads) {
  const int n = blocks * threads;
  int* ticket_of = device_alloc<int>(size_t(n));
  int* next = device_alloc<int>(1);
  EXPECT_EQ(cudaMemset(next, 0, sizeof(int)), cudaSuccess);
  launch("ticket_kernel", ticket_kernel, blocks, threads, nullptr, ticket_of, next, n);
  auto h = to_host(ticket_of, size_t(n));
  cudaFree(ticket_of);
  cudaFree(next);
  return h;
}

// Runs f with one OpenMP thread, so the visiting order is the seeded one alone.
template <class F>
void single_threaded(F f) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  f();
  omp_set_num_threads(saved);
}

}  // namespace

TEST(CudaEmuLaunch, EveryIndexVisitedOnceForOddSizesAndBlockSizes) {
  for (int block : {1, 32, 100, 128, 256, 1024})
    for (int n : {1, 7, 255, 257, 1000, 4099}) {
      int* visits = device_alloc<int>(size_t(n));
      ASSERT_EQ(cudaMemset(visits, 0, size_t(n) * sizeof(int)), cudaSuccess);
      launch("count_visits_kernel", count_visits_kernel, (n + block - 1) / block, block, nullptr, visits, n);
      const auto h = to_host(visits, size_t(n));
      EXPECT_EQ(std::count(h.begin(), h.end(), 1), n) << "block " << block << ", n " << n;
      cudaFree(visits);
    }
}

TEST(CudaEmuLaunch, ThreeDimensionalGridAndBlockCoverEveryThreadOnce) {
  const dim3 grid(3, 5, 2), block(4, 3, 5);
  const size_t n = 3 * 5 * 2 * 4 * 3 * 5;
  int* visits = device_alloc<int>(n);
  ASSERT_EQ(cudaMemset(visits, 0, n * sizeof(int)), cudaSuccess);
  launch("count_visits_3d_kernel", count_visits_3d_kernel, grid, block, nullptr, visits);
  const auto h = to_host(visits, n);
  EXPECT_EQ(size_t(std::count(h.begin(), h.end(), 1)), n);
  cudaFree(visits);
}

TEST(CudaEmuLaunch, SeedsChangeTheOrderOfThreadsAndBlocks) {
  SeedGuard keep;
  single_threaded([] {
    for (const auto& [blocks, threads] : {std::pair{1, 256}, std::pair{64, 1}, std::pair{16, 32}}) {
      gridsph_emu::set_seed(1);
      const auto a = tickets(blocks, threads);
      const auto a_again = tickets(blocks, threads);
      gridsph_emu::set_seed(2);
      const auto b = tickets(blocks, threads);
      EXPECT_EQ(a, a_again) << "same seed, same order";
      EXPECT_NE(a, b) << "another seed, another order (" << blocks << " x " << threads << ")";
      std::vector<int> sorted = a;  // the tickets are a permutation: each thread ran once
      std::sort(sorted.begin(), sorted.end());
      for (int i = 0; i < blocks * threads; ++i) EXPECT_EQ(sorted[size_t(i)], i);
      // Not the identity order either: the emulation does shuffle.
      std::vector<int> identity(sorted);
      EXPECT_NE(a, identity);
    }
  });
}

TEST(CudaEmuLaunch, OrderIndependentKernelGivesTheSameResultForAnySeed) {
  SeedGuard keep;
  const int n = 10007;
  std::vector<int> in(n);
  for (int i = 0; i < n; ++i) in[size_t(i)] = i * 37 % 1001 - 500;
  int* d_in = to_device(in);
  long long* d_out = device_alloc<long long>(size_t(n));
  std::vector<std::vector<long long>> results;
  for (std::uint64_t seed : {1ull, 2ull, 0xdeadbeefull}) {
    gridsph_emu::set_seed(seed);
    launch("square_kernel", square_kernel, (n + 255) / 256, 256, nullptr, d_in, d_out, n);
    results.push_back(to_host(d_out, size_t(n)));
  }
  EXPECT_EQ(results[0], results[1]);
  EXPECT_EQ(results[0], results[2]);
  EXPECT_EQ(results[0][5], (long long)in[5] * in[5]);
  cudaFree(d_in);
  cudaFree(d_out);
}

TEST(CudaEmuLaunch, OrderDependentKernelIsExposedBySeeds) {
  SeedGuard keep;
  const int n = 512;
  int* a = device_alloc<int>(size_t(n));
  std::vector<std::vector<int>> results;
  single_threaded([&] {
    for (std::uint64_t seed : {1ull, 2ull}) {
      gridsph_emu::set_seed(seed);
      EXPECT_EQ(cudaMemset(a, 0, size_t(n) * sizeof(int)), cudaSuccess);
      launch("racy_shift_kernel", racy_shift_kernel, 1, n, nullptr, a, n);
      results.push_back(to_host(a, size_t(n)));
    }
  });
  EXPECT_NE(results[0], results[1]) << "a race between threads gives different results under different seeds";
  cudaFree(a);
}

TEST(CudaEmuLaunch, InvalidConfigurationsAreRefusedAndDoNotRun) {
  int* flag = device_alloc<int>(1);  // stays -1 (fresh memory) unless a kernel runs
  struct Config {
    dim3 grid, block;
    const char* why;
  };
  const Config bad[] = {{dim3(1), dim3(1025), "1025 threads"},      {dim3(0), dim3(32), "0 blocks"},
                        {dim3(1, 70000), dim3(32), "grid y 70000"}, {dim3(1), dim3(0), "0 threads"},
                        {dim3(1), dim3(32, 32, 2), "2048 threads"}, {dim3(1), dim3(1, 1, 65), "block z 65"},
                        {dim3(1, 1, 65536), dim3(1), "grid z 65536"}};
  for (const Config& c : bad) {
    EXPECT_EQ(gridsph_emu::launch("write_one_kernel", write_one_kernel, c.grid, c.block, 0, nullptr, flag),
              cudaErrorInvalidConfiguration)
        << c.why;
    EXPECT_EQ(cudaGetLastError(), cudaErrorInvalidConfiguration) << c.why;
    EXPECT_EQ(cudaGetLastError(), cudaSuccess) << "cudaGetLastError resets";
    EXPECT_EQ(to_host(flag, 1)[0], -1) << c.why << ": the kernel must not run";
  }
  EXPECT_EQ(gridsph_emu::launch("write_one_kernel", write_one_kernel, 1, 1, 1024, nullptr, flag),
            cudaErrorInvalidConfiguration)
      << "dynamic shared memory";
  cudaGetLastError();

  // Through the helper: an exception naming the kernel and the runtime's message.
  try {
    launch("write_one_kernel", write_one_kernel, 1, 1025, nullptr, flag);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("write_one_kernel"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("invalid configuration argument"), std::string::npos) << e.what();
  }
  EXPECT_EQ(cudaGetLastError(), cudaSuccess) << "the helper consumed the error";

  // The limits themselves are allowed.
  launch("write_one_kernel", write_one_kernel, dim3(1, 65535), dim3(1), nullptr, flag);
  EXPECT_EQ(to_host(flag, 1)[0], 1);
  launch("write_one_kernel", write_one_kernel, 1, dim3(1, 16, 64), nullptr, flag);
  launch("write_one_kernel", write_one_kernel, 1, 1024, nullptr, flag);
  cudaFree(flag);
}

TEST(CudaEmuLaunch, HostPointersAreReportedAndRefused) {
  const auto before = gridsph_emu::stats().launches;
  int on_stack[16] = {};
  EXPECT_EQ(gridsph_emu::launch("count_visits_kernel", count_visits_kernel, 1, 16, 0, nullptr, on_stack, 16),
            cudaErrorInvalidValue);
  EXPECT_EQ(cudaGetLastError(), cudaErrorInvalidValue);
  EXPECT_EQ(on_stack[0], 0) << "not run";

  std::vector<int> on_heap(1000, 0);
  EXPECT_THROW(launch("count_visits_kernel", count_visits_kernel, 4, 256, nullptr, on_heap.data(), 1000),
               std::runtime_error);
  EXPECT_EQ(on_heap[0], 0);

  // Inside a struct passed by value.
  EXPECT_THROW(launch("span_kernel", span_kernel, 4, 256, nullptr, Span{1000, on_heap.data()}), std::runtime_error);
  EXPECT_EQ(gridsph_emu::stats().launches, before) << "nothing ran";

  // Device and pinned pointers are fine, also one past the end.
  int* dev = device_alloc<int>(1000);
  launch("span_kernel", span_kernel, 4, 256, nullptr, Span{1000, dev});
  EXPECT_EQ(to_host(dev, 1000)[999], 7);
  int* pinned = nullptr;
  ASSERT_EQ(cudaMallocHost(&pinned, 1000 * sizeof(int)), cudaSuccess);
  launch("span_kernel", span_kernel, 4, 256, nullptr, Span{1000, pinned});
  EXPECT_EQ(pinned[999], 7);
  launch("span_kernel", span_kernel, 1, 1, nullptr, Span{0, dev + 1000});
  EXPECT_EQ(gridsph_emu::stats().launches, before + 3);

  // A pointer into freed device memory is refused too.
  cudaFree(dev);
  EXPECT_THROW(launch("span_kernel", span_kernel, 4, 256, nullptr, Span{1000, dev}), std::runtime_error);
  cudaFreeHost(pinned);
}

TEST(CudaEmuLaunch, NumbersAreNotMistakenForHostPointers) {
  int* out = device_alloc<int>(1);
  for (const Grid2& g : {Grid2{{5, 1000}, {0.5f, 0.0f}, 2.0}, Grid2{{123456, 22000}, {-9.81f, 1e-3f}, 1e-5},
                         Grid2{{100000, 32700}, {0.0f, 0.0f}, 0.0}})
    EXPECT_NO_THROW(launch("grid_kernel", grid_kernel, 1, 1, nullptr, g, out));
  cudaFree(out);
}

TEST(CudaEmuLaunch, AtomicsUnderOpenMpGiveExactCounts) {
  const int n = 1000 * 128 + 17;
  int* count = device_alloc<int>(1);
  int* imax = device_alloc<int>(1);
  int* imin = device_alloc<int>(1);
  unsigned long long* ull = device_alloc<unsigned long long>(1);
  float* fsum = device_alloc<float>(1);
  double* dsum = device_alloc<double>(1);
  unsigned* cas_count = device_alloc<unsigned>(1);
  const int big = 1 << 30;
  ASSERT_EQ(cudaMemset(count, 0, sizeof(int)), cudaSuccess);
  ASSERT_EQ(cudaMemset(ull, 0, sizeof(unsigned long long)), cudaSuccess);
  ASSERT_EQ(cudaMemset(fsum, 0, sizeof(float)), cudaSuccess);
  ASSERT_EQ(cudaMemset(dsum, 0, sizeof(double)), cudaSuccess);
  ASSERT_EQ(cudaMemset(cas_count, 0, sizeof(unsigned)), cudaSuccess);
  ASSERT_EQ(cudaMemcpy(imin, &big, sizeof big, cudaMemcpyHostToDevice), cudaSuccess);
  ASSERT_EQ(cudaMemset(imax, 0xff, sizeof(int)), cudaSuccess);  // -1
  launch("atomics_kernel", atomics_kernel, (n + 127) / 128, 128, nullptr, count, imax, imin, ull, fsum, dsum, cas_count,
         n);
  EXPECT_EQ(to_host(count, 1)[0], n);
  EXPECT_EQ(to_host(imax, 1)[0], n - 1);
  EXPECT_EQ(to_host(imin, 1)[0], 0);
  EXPECT_EQ(to_host(ull, 1)[0], (unsigned long long)n);
  EXPECT_EQ(to_host(fsum, 1)[0], float(n));  // exact: n < 2^24
  EXPECT_EQ(to_host(dsum, 1)[0], 0.5 * n);
  EXPECT_EQ(to_host(cas_count, 1)[0], unsigned(n));
  for (void* p : {static_cast<void*>(count), static_cast<void*>(imax), static_cast<void*>(imin),
                  static_cast<void*>(ull), static_cast<void*>(fsum), static_cast<void*>(dsum),
                  static_cast<void*>(cas_count)})
    cudaFree(p);
}

TEST(CudaEmuLaunch, UnknownStreamIsRefused) {
  int* flag = device_alloc<int>(1);
  cudaStream_t s = nullptr;
  ASSERT_EQ(cudaStreamCreateWithFlags(&s, cudaStreamNonBlocking), cudaSuccess);
  launch("write_one_kernel", write_one_kernel, 1, 1, s, flag);
  ASSERT_EQ(cudaStreamDestroy(s), cudaSuccess);
  EXPECT_EQ(gridsph_emu::launch("write_one_kernel", write_one_kernel, 1, 1, 0, s, flag), cudaErrorInvalidResourceHandle);
  cudaGetLastError();
  cudaFree(flag);
}

TEST(CudaEmuLaunch, DeviceMemoryReachedThroughDevicePointersIsAccessible) {
  const int n = 3;
  int* arrays[n];
  for (int k = 0; k < n; ++k) arrays[k] = to_device(std::vector<int>{10 * k, 10 * k + 1, 10 * k + 2});
  int** table = device_alloc<int*>(n);
  ASSERT_EQ(cudaMemcpy(table, arrays, sizeof arrays, cudaMemcpyHostToDevice), cudaSuccess);
  int* out = device_alloc<int>(n);
  launch("gather_through_table_kernel", gather_through_table_kernel, 1, 32, nullptr, table, out, n);
  EXPECT_EQ(to_host(out, n), (std::vector<int>{0, 11, 22}));
  for (int* a : arrays) cudaFree(a);
  cudaFree(table);
  cudaFree(out);
}
