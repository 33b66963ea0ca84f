// The emulated CUB algorithms against the standard library, and their argument checks.
#include <cub/cub.cuh>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "emu_test_util.hpp"

using namespace gridsph_emu_test;

namespace {

struct Payload {  // a trivially copyable value that is not a number
  double a;
  int32_t b;
  bool operator==(const Payload& o) const { return a == o.a && b == o.b; }
};

template <class K>
std::vector<K> random_keys(size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<K> k(n);
  for (auto& x : k) x = K(rng());
  // Some duplicates in the sorted bits, so stability matters.
  for (size_t i = 0; i + 7 < n; i += 7) k[i + 3] = k[i];
  return k;
}

// Reference: std::stable_sort of (key, value) by the key's bits [begin, end).
template <class K, class V>
void reference_sort(std::vector<K>& keys, std::vector<V>& values, int begin, int end) {
  const K mask = end - begin >= int(sizeof(K) * 8) ? ~K(0) : K((K(1) << (end - begin)) - 1);
  std::vector<size_t> order(keys.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return ((keys[a] >> begin) & mask) < ((keys[b] >> begin) & mask);
  });
  std::vector<K> k2(keys.size());
  std::vector<V> v2(values.size());
  for (size_t i = 0; i < order.size(); ++i) {
    k2[i] = keys[order[i]];
    v2[i] = values[order[i]];
  }
  keys.swap(k2);
  values.swap(v2);
}

// One two-phase SortPairs on the device, compared with the reference.
template <class K, class V>
void check_sort_pairs(const std::vector<K>& keys, const std::vector<V>& values, int begin, int end) {
  const size_t n = keys.size();
  K* kin = to_device(keys);
  K* kout = device_alloc<K>(n);
  V* vin = to_device(values);
  V* vout = device_alloc<V>(n);
  size_t bytes = 0;
  ASSERT_EQ(cub::DeviceRadixSort::SortPairs(nullptr, bytes, kin, kout, vin, vout, int(n), begin, end), cudaSuccess);
  void* temp = nullptr;
  ASSERT_EQ(cudaMalloc(&temp, bytes), cudaSuccess);
  ASSERT_EQ(cub::DeviceRadixSort::SortPairs(temp, bytes, kin, kout, vin, vout, int(n), begin, end), cudaSuccess);
  auto ref_k = keys;
  auto ref_v = values;
  reference_sort(ref_k, ref_v, begin, end);
  EXPECT_EQ(to_host(kout, n), ref_k) << "n " << n << ", bits [" << begin << ", " << end << ")";
  EXPECT_EQ(to_host(vout, n), ref_v) << "n " << n << ", bits [" << begin << ", " << end << ")";
  EXPECT_EQ(to_host(kin, n), keys) << "the input is left unchanged";
  cudaFree(temp);
  cudaFree(kin);
  cudaFree(kout);
  cudaFree(vin);
  cudaFree(vout);
}

}  // namespace

TEST(CudaEmuCub, SortPairs32BitKeysEqualsStableSortByTheMaskedBits) {
  for (size_t n : {size_t(0), size_t(1), size_t(1023), size_t(100000)}) {
    const auto keys = random_keys<uint32_t>(n, 42 + n);
    std::vector<int32_t> values(n);
    std::iota(values.begin(), values.end(), 0);
    for (const auto& [b, e] : {std::pair{0, 32}, std::pair{0, 8}, std::pair{4, 20}, std::pair{0, 17},
                              std::pair{8, 9}, std::pair{31, 32}, std::pair{5, 5}})
      check_sort_pairs(keys, values, b, e);
  }
}

TEST(CudaEmuCub, SortPairs64BitKeysAnyValueType) {
  for (size_t n : {size_t(0), size_t(1), size_t(100000)}) {
    const auto keys = random_keys<uint64_t>(n, 7 + n);
    std::vector<Payload> values(n);
    for (size_t i = 0; i < n; ++i) values[i] = Payload{double(i) * 0.5, int32_t(i)};
    for (const auto& [b, e] : {std::pair{0, 64}, std::pair{3, 47}, std::pair{60, 64}, std::pair{32, 64}})
      check_sort_pairs(keys, values, b, e);
  }
}

TEST(CudaEmuCub, SortKeysMatchesStdSort) {
  const size_t n = 5000;
  const auto keys = random_keys<uint64_t>(n, 3);
  uint64_t* kin = to_device(keys);
  uint64_t* kout = device_alloc<uint64_t>(n);
  size_t bytes = 0;
  ASSERT_EQ(cub::DeviceRadixSort::SortKeys(nullptr, bytes, kin, kout, n), cudaSuccess);
  void* temp = nullptr;
  ASSERT_EQ(cudaMalloc(&temp, bytes), cudaSuccess);
  ASSERT_EQ(cub::DeviceRadixSort::SortKeys(temp, bytes, kin, kout, n), cudaSuccess);
  auto ref = keys;
  std::sort(ref.begin(), ref.end());
  EXPECT_EQ(to_host(kout, n), ref);
  cudaFree(temp);
  cudaFree(kin);
  cudaFree(kout);
}

TEST(CudaEmuCub, SortArgumentsAreChecked) {
  const int n = 100;
  uint32_t* keys = device_alloc<uint32_t>(n);
  uint32_t* keys_out = device_alloc<uint32_t>(n);
  int32_t* vals = device_alloc<int32_t>(n);
  int32_t* vals_out = device_alloc<int32_t>(n);
  size_t bytes = 0;
  ASSERT_EQ(cub::DeviceRadixSort::SortPairs(nullptr, bytes, keys, keys_out, vals, vals_out, n), cudaSuccess);
  void* temp = nullptr;
  ASSERT_EQ(cudaMalloc(&temp, bytes), cudaSuccess);
  std::vector<unsigned char> host_temp(bytes);
  size_t less = bytes - 1;
  EXPECT_EQ(cub::DeviceRadixSort::SortPairs(temp, less, keys, keys_out, vals, vals_out, n), cudaErrorInvalidValue)
      << "temp smaller than asked for";
  size_t more = bytes + 1;
  EXPECT_EQ(cub::DeviceRadixSort::SortPairs(temp, more, keys, keys_out, vals, vals_out, n), cudaErrorInvalidValue)
      << "temp_storage_bytes beyond its allocation";
  EXPECT_EQ(cub::DeviceRadixSort::SortPairs(host_temp.data(), bytes, keys, keys_out, vals, vals_out, n),
            cudaErrorInvalidValue)
      << "host temp";
  EXPECT_EQ(cub::DeviceRadixSort::SortPairs(temp, bytes, keys, keys, vals, vals_out, n), cudaErrorInvalidValue)
      << "keys_in and keys_out overlap";
  EXPECT_EQ(cub::DeviceRadixSort::SortPairs(temp, bytes, keys, keys_out + 1, vals, vals_out, n - 1),
            cudaSuccess) << "an interior range that fits";
  EXPECT_EQ(cub::DeviceRadixSort::SortPairs(temp, bytes, keys, keys_out + 1, vals, vals_out, n),
            cudaErrorInvalidValue)
      << "keys_out runs past its allocation";
  EXPECT_EQ(cub::DeviceRadixSort::SortPairs(temp, bytes, keys, keys_out, vals, vals_out, n, 0, 33),
            cudaErrorInvalidValue)
      << "bit range beyond the key";
  EXPECT_EQ(cub::DeviceRadixSort::SortPairs(temp, bytes, keys, keys_out, vals, vals_out, -1), cudaErrorInvalidValue);
  EXPECT_EQ(cudaGetLastError(), cudaErrorInvalidValue);
  for (void* p : {temp, static_cast<void*>(keys), static_cast<void*>(keys_out), static_cast<void*>(vals),
                  static_cast<void*>(vals_out)})
    cudaFree(p);
}

template <class T>
void check_reductions(const std::vector<T>& h) {
  const size_t n = h.size();
  T* in = to_device(h);
  T* out = device_alloc<T>(1);
  size_t bytes = 0;
  ASSERT_EQ(cub::DeviceReduce::Min(nullptr, bytes, in, out, n), cudaSuccess);
  void* temp = nullptr;
  ASSERT_EQ(cudaMalloc(&temp, bytes), cudaSuccess);
  ASSERT_EQ(cub::DeviceReduce::Min(temp, bytes, in, out, n), cudaSuccess);
  EXPECT_EQ(to_host(out, 1)[0], n ? *std::min_element(h.begin(), h.end()) : std::numeric_limits<T>::max());
  ASSERT_EQ(cub::DeviceReduce::Max(temp, bytes, in, out, n), cudaSuccess);
  EXPECT_EQ(to_host(out, 1)[0], n ? *std::max_element(h.begin(), h.end()) : std::numeric_limits<T>::lowest());
  ASSERT_EQ(cub::DeviceReduce::Sum(temp, bytes, in, out, n), cudaSuccess);
  EXPECT_EQ(to_host(out, 1)[0], std::accumulate(h.begin(), h.end(), T(0)));  // same left-to-right order
  cudaFree(temp);
  cudaFree(in);
  cudaFree(out);
}

TEST(CudaEmuCub, ReduceMinMaxSumMatchStdAlgorithms) {
  std::mt19937_64 rng(11);
  for (size_t n : {size_t(0), size_t(1), size_t(77777)}) {
    std::vector<float> f(n);
    std::vector<double> d(n);
    std::vector<int> i(n);
    std::uniform_real_distribution<double> u(-1e3, 1e3);
    for (size_t k = 0; k < n; ++k) {
      d[k] = u(rng);
      f[k] = float(d[k]);
      i[k] = int(rng() % 2001) - 1000;
    }
    check_reductions(f);
    check_reductions(d);
    check_reductions(i);
  }
}

TEST(CudaEmuCub, ScanMatchesStdScans) {
  const size_t n = 12345;
  std::vector<int> h(n);
  for (size_t k = 0; k < n; ++k) h[k] = int(k % 17) - 8;
  int* in = to_device(h);
  int* out = device_alloc<int>(n);
  size_t bytes = 0;
  ASSERT_EQ(cub::DeviceScan::ExclusiveSum(nullptr, bytes, in, out, n), cudaSuccess);
  void* temp = nullptr;
  ASSERT_EQ(cudaMalloc(&temp, bytes), cudaSuccess);
  std::vector<int> ref(n);
  ASSERT_EQ(cub::DeviceScan::ExclusiveSum(temp, bytes, in, out, n), cudaSuccess);
  std::exclusive_scan(h.begin(), h.end(), ref.begin(), 0);
  EXPECT_EQ(to_host(out, n), ref);
  ASSERT_EQ(cub::DeviceScan::InclusiveSum(temp, bytes, in, out, n), cudaSuccess);
  std::inclusive_scan(h.begin(), h.end(), ref.begin());
  EXPECT_EQ(to_host(out, n), ref);
  ASSERT_EQ(cub::DeviceScan::InclusiveSum(temp, bytes, in, in, n), cudaSuccess) << "in place is allowed";
  EXPECT_EQ(to_host(in, n), ref);
  EXPECT_EQ(cub::DeviceScan::InclusiveSum(temp, bytes, in, in + 1, n - 1), cudaErrorInvalidValue)
      << "a shifted overlap is not";
  cudaGetLastError();
  cudaFree(temp);
  cudaFree(in);
  cudaFree(out);
}

TEST(CudaEmuCub, SelectFlaggedMatchesCopyIf) {
  const size_t n = 9999;
  std::vector<double> h(n);
  std::vector<char> flags(n);
  for (size_t k = 0; k < n; ++k) {
    h[k] = double(k) * 1.25;
    flags[k] = char(k % 3 == 0 || k % 7 == 0);
  }
  double* in = to_device(h);
  char* d_flags = to_device(flags);
  double* out = device_alloc<double>(n);
  int* count = device_alloc<int>(1);
  size_t bytes = 0;
  ASSERT_EQ(cub::DeviceSelect::Flagged(nullptr, bytes, in, d_flags, out, count, n), cudaSuccess);
  void* temp = nullptr;
  ASSERT_EQ(cudaMalloc(&temp, bytes), cudaSuccess);
  ASSERT_EQ(cub::DeviceSelect::Flagged(temp, bytes, in, d_flags, out, count, n), cudaSuccess);
  std::vector<double> ref;
  for (size_t k = 0; k < n; ++k)
    if (flags[k]) ref.push_back(h[k]);
  const int m = to_host(count, 1)[0];
  ASSERT_EQ(size_t(m), ref.size());
  EXPECT_EQ(to_host(out, size_t(m)), ref);
  // An output too small for what is selected is refused before anything is written.
  double* small = device_alloc<double>(10);
  EXPECT_EQ(cub::DeviceSelect::Flagged(temp, bytes, in, d_flags, small, count, n), cudaErrorInvalidValue);
  cudaGetLastError();
  for (void* p : {temp, static_cast<void*>(in), static_cast<void*>(d_flags), static_cast<void*>(out),
                  static_cast<void*>(count), static_cast<void*>(small)})
    cudaFree(p);
}
