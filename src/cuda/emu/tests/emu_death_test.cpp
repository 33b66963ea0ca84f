// What the emulated device stops with a message: host code on device memory, kernels past the end
// of an allocation, use after free, __syncthreads; and faults that are not its business still
// reach the previous SIGSEGV handler (the default one, or AddressSanitizer's).
#include <signal.h>
#include <sys/mman.h>

#include "cuda/launch.cuh"
#include "emu_test_util.hpp"

using gridsph::cuda_detail::launch;
using namespace gridsph_emu_test;

namespace {

__global__ void read_past_end_kernel(const int* in, int* out, int n) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i <= n) out[0] = in[i];  // the bug: <= instead of <
}

__global__ void write_past_end_kernel(int* out, int n) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i <= n) out[i] = i;  // the bug: <= instead of <
}

__global__ void read_through_table_kernel(int* const* table, int* out) { out[0] = table[0][0]; }

__global__ void wild_kernel(const int* p, int* out) { out[0] = p[0]; }

__global__ void sync_kernel(int* out) {
  out[threadIdx.x] = 1;
  __syncthreads();
}

int host_read(const int* p) { return *static_cast<const volatile int*>(p); }

// Death tests run the test in a fresh process: no OpenMP threads already there to worry about.
class CudaEmuDeathTest : public ::testing::Test {
 protected:
  void SetUp() override { GTEST_FLAG_SET(death_test_style, "threadsafe"); }
};

}  // namespace

TEST_F(CudaEmuDeathTest, HostReadOfDeviceMemoryAborts) {
  EXPECT_DEATH(
      {
        int* d = device_alloc<int>(16);
        host_read(d + 3);
      },
      "gridsph emulated CUDA: host code touched device memory at 0x[0-9a-f]+ \\(allocation of 64 bytes at 0x[0-9a-f]+\\)");
}

TEST_F(CudaEmuDeathTest, HostWriteOfDeviceMemoryAborts) {
  EXPECT_DEATH(
      {
        double* d = device_alloc<double>(1000);
        d[999] = 1.0;
      },
      "host code touched device memory at 0x[0-9a-f]+ \\(allocation of 8000 bytes at 0x[0-9a-f]+\\)");
}

TEST_F(CudaEmuDeathTest, HostReadOfFreedDeviceMemoryAborts) {
  EXPECT_DEATH(
      {
        int* d = device_alloc<int>(16);
        cudaFree(d);
        host_read(d);
      },
      "host code touched freed device memory at 0x[0-9a-f]+ \\(allocation of 64 bytes at 0x[0-9a-f]+, freed\\)");
}

TEST_F(CudaEmuDeathTest, MemoryAKernelReachedIsClosedToTheHostAgain) {
  EXPECT_DEATH(
      {
        int* data = device_alloc<int>(1);
        int** table = device_alloc<int*>(1);
        cudaMemcpy(table, &data, sizeof data, cudaMemcpyHostToDevice);
        int* out = device_alloc<int>(1);
        launch("read_through_table_kernel", read_through_table_kernel, 1, 1, nullptr, table, out);
        host_read(data);  // opened for the kernel on demand, closed after it
      },
      "host code touched device memory at 0x[0-9a-f]+ \\(allocation of 4 bytes at 0x[0-9a-f]+\\)");
}

TEST_F(CudaEmuDeathTest, KernelReadingPastTheEndFaultsOnTheGuardPage) {
  // 1024 ints = 4096 bytes: the allocation ends exactly at the guard page.
  EXPECT_DEATH(
      {
        const int n = 1024;
        int* in = device_alloc<int>(n);
        int* out = device_alloc<int>(1);
        launch("read_past_end_kernel", read_past_end_kernel, (n + 255) / 256 + 1, 256, nullptr, in, out, n);
      },
      "kernel read_past_end_kernel touched device memory at 0x[0-9a-f]+ \\(0 bytes past the end of the allocation "
      "of 4096 bytes");
}

TEST_F(CudaEmuDeathTest, KernelWritingPastTheEndIsCaughtByTheCanary) {
  // 100 ints = 400 bytes: the write lands in the slack before the guard page.
  EXPECT_DEATH(
      {
        const int n = 100;
        int* out = device_alloc<int>(n);
        launch("write_past_end_kernel", write_past_end_kernel, 1, 128, nullptr, out, n);
      },
      "after kernel write_past_end_kernel: the byte at 0x[0-9a-f]+, 0 bytes past the end of the device allocation "
      "of 400 bytes");
}

TEST_F(CudaEmuDeathTest, KernelFaultingElsewhereIsNamed) {
  // An address that is mapped nowhere passes the host-pointer scan, and faults in the kernel.
  int* out = device_alloc<int>(1);  // first: it must not take the address given up below
  void* gone = mmap(nullptr, 4096, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(gone, MAP_FAILED);
  munmap(gone, 4096);
  EXPECT_DEATH(launch("wild_kernel", wild_kernel, 1, 1, nullptr, static_cast<const int*>(gone), out),
      "kernel wild_kernel faulted at 0x[0-9a-f]+, which is no memory of the emulated device");
}

TEST_F(CudaEmuDeathTest, SyncthreadsIsRefused) {
  EXPECT_DEATH(
      {
        int* out = device_alloc<int>(32);
        launch("sync_kernel", sync_kernel, 1, 32, nullptr, out);
      },
      "__syncthreads\\(\\) in kernel sync_kernel is not supported");
}

TEST_F(CudaEmuDeathTest, OtherFaultsReachThePreviousHandler) {
  int* d = device_alloc<int>(4);  // the emulation's handler is installed
  (void)d;
  // An address that was mapped and is no longer: a fault the emulation does not own.
  void* gone = mmap(nullptr, 4096, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(gone, MAP_FAILED);
  munmap(gone, 4096);
#if defined(__SANITIZE_ADDRESS__)
  EXPECT_DEATH(host_read(static_cast<const int*>(gone)), "AddressSanitizer: SEGV");
#else
  EXPECT_EXIT(host_read(static_cast<const int*>(gone)), ::testing::KilledBySignal(SIGSEGV), "");
#endif
}

TEST_F(CudaEmuDeathTest, SeedComesFromTheEnvironment) {
  // In a fresh process, whose emulated device is created by the first call after setenv.
  EXPECT_EXIT(
      {
        setenv("GRIDSPH_EMU_SEED", "0x2a", 1);
        std::exit(gridsph_emu::seed() == 42 ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST_F(CudaEmuDeathTest, ProtectionCanBeTurnedOff) {
  // GRIDSPH_EMU_PROTECT=0: host code may read device memory (fresh: -1); exits normally.
  EXPECT_EXIT(
      {
        setenv("GRIDSPH_EMU_PROTECT", "0", 1);
        int* d = device_alloc<int>(4);
        std::exit(host_read(d) == -1 ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}
