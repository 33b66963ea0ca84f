#pragma once
// Small RAII helpers for the CUDA backend: a typed device allocation and a checked runtime call.
#include <cuda_runtime.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace gridsph::cuda_detail {

[[noreturn]] inline void throw_cuda(cudaError_t e, const char* what, const char* file, int line) {
  throw std::runtime_error(std::string("CUDA error in ") + what + " (" + file + ":" + std::to_string(line) +
                           "): " + cudaGetErrorName(e) + ": " + cudaGetErrorString(e));
}

#define GRIDSPH_CUDA_CHECK(call)                                                       \
  do {                                                                                 \
    const cudaError_t gridsph_err_ = (call);                                           \
    if (gridsph_err_ != cudaSuccess)                                                   \
      ::gridsph::cuda_detail::throw_cuda(gridsph_err_, #call, __FILE__, __LINE__);     \
  } while (0)

// Checks the launch of the kernel just enqueued (configuration errors; execution errors show up
// at the next synchronisation).
#define GRIDSPH_CUDA_LAUNCH_CHECK() GRIDSPH_CUDA_CHECK(cudaGetLastError())

// An uninitialised device array of n elements; movable, not copyable. n == 0 holds no memory.
template <class T>
class DeviceBuffer {
 public:
  using value_type = T;
  DeviceBuffer() = default;
  explicit DeviceBuffer(size_t n) { resize(n); }
  ~DeviceBuffer() { release(); }
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;
  DeviceBuffer(DeviceBuffer&& o) noexcept : p_(std::exchange(o.p_, nullptr)), n_(std::exchange(o.n_, 0)) {}
  DeviceBuffer& operator=(DeviceBuffer&& o) noexcept {
    if (this != &o) {
      release();
      p_ = std::exchange(o.p_, nullptr);
      n_ = std::exchange(o.n_, 0);
    }
    return *this;
  }

  void resize(size_t n) {
    release();
    if (n > 0) GRIDSPH_CUDA_CHECK(cudaMalloc(reinterpret_cast<void**>(&p_), n * sizeof(T)));
    n_ = n;
  }
  T* data() const { return p_; }
  size_t size() const { return n_; }
  size_t bytes() const { return n_ * sizeof(T); }
  void swap(DeviceBuffer& o) noexcept {
    std::swap(p_, o.p_);
    std::swap(n_, o.n_);
  }

 private:
  void release() noexcept {
    if (p_) cudaFree(p_);
    p_ = nullptr;
    n_ = 0;
  }
  T* p_ = nullptr;
  size_t n_ = 0;
};

// Page-locked host memory that grows on demand (contents are not kept): the staging area of the
// particles a decomposed run sends and receives, so the copies to and from the device are DMA.
class PinnedBuffer {
 public:
  PinnedBuffer() = default;
  ~PinnedBuffer() {
    if (p_) cudaFreeHost(p_);
  }
  PinnedBuffer(const PinnedBuffer&) = delete;
  PinnedBuffer& operator=(const PinnedBuffer&) = delete;
  unsigned char* room(size_t bytes) {
    if (bytes > n_) {
      if (p_) cudaFreeHost(p_);
      p_ = nullptr;
      n_ = 0;
      const size_t want = bytes + bytes / 2;
      GRIDSPH_CUDA_CHECK(cudaMallocHost(reinterpret_cast<void**>(&p_), want));
      n_ = want;
    }
    return p_;
  }

 private:
  unsigned char* p_ = nullptr;
  size_t n_ = 0;
};

}  // namespace gridsph::cuda_detail
