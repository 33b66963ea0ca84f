#pragma once
// Helpers of the emulated-device tests: typed device buffers and copies that fail the test, not
// the program, on an error.
#include <cuda_runtime.h>
#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

namespace gridsph_emu_test {

template <class T>
T* device_alloc(size_t n) {
  void* p = nullptr;
  EXPECT_EQ(cudaMalloc(&p, n * sizeof(T)), cudaSuccess);
  return static_cast<T*>(p);
}

template <class T>
std::vector<T> to_host(const T* d, size_t n) {
  std::vector<T> h(n);
  if (n > 0) {
    EXPECT_EQ(cudaMemcpy(h.data(), d, n * sizeof(T), cudaMemcpyDeviceToHost), cudaSuccess);
  }
  return h;
}

template <class T>
T* to_device(const std::vector<T>& h) {
  T* d = device_alloc<T>(h.size());
  if (!h.empty()) {
    EXPECT_EQ(cudaMemcpy(d, h.data(), h.size() * sizeof(T), cudaMemcpyHostToDevice), cudaSuccess);
  }
  return d;
}

// Restores the launch-order seed a test changes.
class SeedGuard {
 public:
  SeedGuard() : saved_(gridsph_emu::seed()) {}
  ~SeedGuard() { gridsph_emu::set_seed(saved_); }

 private:
  std::uint64_t saved_;
};

}  // namespace gridsph_emu_test
