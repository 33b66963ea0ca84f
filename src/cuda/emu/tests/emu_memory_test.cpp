// Memory of the emulated device: fresh allocations read as NaN / -1, copies and fills checked
// against the direction and the allocation's extent, frees checked.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "emu_test_util.hpp"

using namespace gridsph_emu_test;

TEST(CudaEmuMemory, FreshAllocationsReadAsNanAndMinusOne) {
  float* f = device_alloc<float>(33);
  double* d = device_alloc<double>(17);
  int32_t* i = device_alloc<int32_t>(5);
  for (float v : to_host(f, 33)) EXPECT_TRUE(std::isnan(v));
  for (double v : to_host(d, 17)) EXPECT_TRUE(std::isnan(v));
  for (int32_t v : to_host(i, 5)) EXPECT_EQ(v, -1);
  double* pinned = nullptr;
  ASSERT_EQ(cudaMallocHost(&pinned, 3 * sizeof(double)), cudaSuccess);
  EXPECT_TRUE(std::isnan(pinned[2]));
  pinned[2] = 1.5;  // pinned memory is host memory: direct access is fine
  EXPECT_EQ(pinned[2], 1.5);
  cudaFreeHost(pinned);
  cudaFree(f);
  cudaFree(d);
  cudaFree(i);
}

TEST(CudaEmuMemory, AllocationsAreAlignedAndCounted) {
  const auto before = gridsph_emu::stats();
  void* a = nullptr;
  void* b = nullptr;
  ASSERT_EQ(cudaMalloc(&a, 100), cudaSuccess);
  ASSERT_EQ(cudaMalloc(&b, 5000), cudaSuccess);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(a) % 256, 0u);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(b) % 256, 0u);
  auto s = gridsph_emu::stats();
  EXPECT_EQ(s.allocations_live, before.allocations_live + 2);
  EXPECT_EQ(s.device_bytes_live, before.device_bytes_live + 5100);
  EXPECT_GE(s.peak_device_bytes, s.device_bytes_live);
  size_t free_bytes = 0, total = 0;
  ASSERT_EQ(cudaMemGetInfo(&free_bytes, &total), cudaSuccess);
  EXPECT_EQ(total - free_bytes, s.device_bytes_live);
  cudaFree(a);
  cudaFree(b);
  s = gridsph_emu::stats();
  EXPECT_EQ(s.allocations_live, before.allocations_live);
  EXPECT_EQ(s.device_bytes_live, before.device_bytes_live);

  void* zero = reinterpret_cast<void*>(1);
  EXPECT_EQ(cudaMalloc(&zero, 0), cudaSuccess);
  EXPECT_EQ(zero, nullptr);
  EXPECT_EQ(cudaFree(nullptr), cudaSuccess);
  void* huge = nullptr;
  EXPECT_EQ(cudaMalloc(&huge, size_t(1) << 40), cudaErrorMemoryAllocation);
  EXPECT_EQ(cudaGetLastError(), cudaErrorMemoryAllocation);
}

TEST(CudaEmuMemory, CopiesRoundTripAndAreCounted) {
  std::vector<int> h(1000);
  for (int k = 0; k < 1000; ++k) h[size_t(k)] = k * k;
  const auto before = gridsph_emu::stats().bytes_copied;
  int* a = to_device(h);
  int* b = device_alloc<int>(1000);
  cudaStream_t s = nullptr;
  ASSERT_EQ(cudaStreamCreate(&s), cudaSuccess);
  ASSERT_EQ(cudaMemcpyAsync(b, a, 4000, cudaMemcpyDeviceToDevice, s), cudaSuccess);
  ASSERT_EQ(cudaStreamSynchronize(s), cudaSuccess);
  EXPECT_EQ(to_host(b, 1000), h);
  ASSERT_EQ(cudaMemcpy(b + 10, a, 40, cudaMemcpyDefault), cudaSuccess);
  EXPECT_EQ(to_host(b, 20)[19], 81);
  EXPECT_EQ(gridsph_emu::stats().bytes_copied, before + 4000 + 4000 + 4000 + 40 + 80);
  ASSERT_EQ(cudaMemsetAsync(b + 1, 0, 8, s), cudaSuccess);
  const auto back = to_host(b, 4);
  EXPECT_EQ(back[0], 0);
  EXPECT_EQ(back[1], 0);
  EXPECT_EQ(back[2], 0);
  EXPECT_EQ(back[3], 9);
  cudaStreamDestroy(s);
  cudaFree(a);
  cudaFree(b);
}

TEST(CudaEmuMemory, WrongDirectionIsAnError) {
  int* d = device_alloc<int>(16);
  int h[16] = {};
  int* pinned = nullptr;
  ASSERT_EQ(cudaMallocHost(&pinned, sizeof h), cudaSuccess);
  // Device pointer where the direction says host, and host pointer where it says device.
  EXPECT_EQ(cudaMemcpy(d, h, sizeof h, cudaMemcpyDeviceToHost), cudaErrorInvalidValue);
  EXPECT_EQ(cudaGetLastError(), cudaErrorInvalidValue);
  EXPECT_EQ(cudaMemcpy(h, d, sizeof h, cudaMemcpyHostToDevice), cudaErrorInvalidValue);
  EXPECT_EQ(cudaMemcpy(h, d, sizeof h, cudaMemcpyHostToHost), cudaErrorInvalidValue);
  EXPECT_EQ(cudaMemcpy(d, h, sizeof h, cudaMemcpyDeviceToDevice), cudaErrorInvalidValue);
  EXPECT_EQ(cudaMemcpy(pinned, d, sizeof h, cudaMemcpyHostToDevice), cudaErrorInvalidValue)
      << "pinned memory is host memory";
  EXPECT_EQ(cudaMemcpy(d, h, sizeof h, static_cast<cudaMemcpyKind>(7)), cudaErrorInvalidMemcpyDirection);
  EXPECT_EQ(cudaGetLastError(), cudaErrorInvalidMemcpyDirection);
  EXPECT_EQ(cudaMemset(h, 0, sizeof h), cudaErrorInvalidValue) << "cudaMemset of host memory";
  EXPECT_EQ(cudaMemset(pinned, 0, sizeof h), cudaErrorInvalidValue);
  EXPECT_EQ(cudaGetLastError(), cudaErrorInvalidValue);
  // The right directions, pinned memory on the host side.
  EXPECT_EQ(cudaMemcpy(d, pinned, sizeof h, cudaMemcpyHostToDevice), cudaSuccess);
  EXPECT_EQ(cudaMemcpy(h, d, sizeof h, cudaMemcpyDeviceToHost), cudaSuccess);
  EXPECT_EQ(cudaMemcpy(h, pinned, sizeof h, cudaMemcpyHostToHost), cudaSuccess);
  EXPECT_EQ(cudaGetLastError(), cudaSuccess);
  cudaFreeHost(pinned);
  cudaFree(d);
}

TEST(CudaEmuMemory, OutOfBoundsCopiesAreErrors) {
  int* d = device_alloc<int>(10);
  std::vector<int> h(20);
  EXPECT_EQ(cudaMemcpy(d, h.data(), 11 * sizeof(int), cudaMemcpyHostToDevice), cudaErrorInvalidValue);
  EXPECT_EQ(cudaMemcpy(h.data(), d + 5, 6 * sizeof(int), cudaMemcpyDeviceToHost), cudaErrorInvalidValue);
  EXPECT_EQ(cudaMemcpy(h.data(), d - 1, sizeof(int), cudaMemcpyDeviceToHost), cudaErrorInvalidValue);
  EXPECT_EQ(cudaMemset(d + 9, 0, 8), cudaErrorInvalidValue);
  EXPECT_EQ(cudaMemcpy(d, d + 2, 4 * sizeof(int), cudaMemcpyDeviceToDevice), cudaErrorInvalidValue) << "overlap";
  EXPECT_EQ(cudaMemcpy(nullptr, d, 4, cudaMemcpyDeviceToHost), cudaErrorInvalidValue);
  // Pinned memory is checked against its allocation too.
  int* pinned = nullptr;
  ASSERT_EQ(cudaMallocHost(&pinned, 4096), cudaSuccess);
  EXPECT_EQ(cudaMemcpy(d, pinned + 1020, 10 * sizeof(int), cudaMemcpyHostToDevice), cudaErrorInvalidValue);
  EXPECT_EQ(cudaMemcpy(d, d, 0, cudaMemcpyDeviceToDevice), cudaSuccess) << "zero bytes: nothing to check";
  cudaGetLastError();
  cudaFreeHost(pinned);
  cudaFree(d);
  EXPECT_EQ(cudaMemcpy(h.data(), d, 4, cudaMemcpyDeviceToHost), cudaErrorInvalidValue) << "freed memory";
  cudaGetLastError();
}

TEST(CudaEmuMemory, BadFreesAreErrors) {
  int* d = device_alloc<int>(10);
  void* pinned = nullptr;
  ASSERT_EQ(cudaMallocHost(&pinned, 64), cudaSuccess);
  int on_stack = 0;
  EXPECT_EQ(cudaFree(d + 1), cudaErrorInvalidValue) << "not the start";
  EXPECT_EQ(cudaFree(&on_stack), cudaErrorInvalidValue);
  EXPECT_EQ(cudaFree(pinned), cudaErrorInvalidValue) << "pinned memory goes to cudaFreeHost";
  EXPECT_EQ(cudaFreeHost(d), cudaErrorInvalidValue);
  EXPECT_EQ(cudaFree(d), cudaSuccess);
  EXPECT_EQ(cudaFree(d), cudaErrorInvalidValue) << "double free";
  EXPECT_EQ(cudaFreeHost(pinned), cudaSuccess);
  cudaGetLastError();
}

TEST(CudaEmuMemory, PointerAttributesTellTheKind) {
  int* d = device_alloc<int>(4);
  void* pinned = nullptr;
  ASSERT_EQ(cudaMallocHost(&pinned, 64), cudaSuccess);
  int h = 0;
  cudaPointerAttributes a{};
  ASSERT_EQ(cudaPointerGetAttributes(&a, d + 1), cudaSuccess);
  EXPECT_EQ(a.type, cudaMemoryTypeDevice);
  EXPECT_EQ(a.device, 0);
  EXPECT_EQ(a.devicePointer, d + 1);
  EXPECT_EQ(a.hostPointer, nullptr);
  ASSERT_EQ(cudaPointerGetAttributes(&a, pinned), cudaSuccess);
  EXPECT_EQ(a.type, cudaMemoryTypeHost);
  EXPECT_EQ(a.hostPointer, pinned);
  ASSERT_EQ(cudaPointerGetAttributes(&a, &h), cudaSuccess);
  EXPECT_EQ(a.type, cudaMemoryTypeUnregistered);
  cudaFreeHost(pinned);
  cudaFree(d);
}
