#pragma once
// Internal: a seeded bijection of [0, n), for the order in which a launch visits blocks and the
// threads of a block. A 4-round Feistel network on the smallest even power of two >= n, walked
// along its cycle until it lands in range: O(1) memory for any grid, no table to build.
#include <cstdint>

namespace gridsph_emu::detail {

constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

class Shuffle {
 public:
  Shuffle(std::uint64_t n, std::uint64_t key) : n_(n) {
    int bits = 2;
    while (bits < 64 && (std::uint64_t(1) << bits) < n) ++bits;
    bits += bits % 2;
    half_ = bits / 2;
    mask_ = (std::uint64_t(1) << half_) - 1;
    for (int r = 0; r < 4; ++r) keys_[r] = splitmix64(key + std::uint64_t(r));
  }
  // The i-th element of the order, i < n.
  std::uint64_t operator()(std::uint64_t i) const {
    if (n_ <= 1) return i;
    std::uint64_t x = i;
    do x = feistel(x);
    while (x >= n_);  // i's cycle returns below n: the walk ends, and stays a bijection
    return x;
  }

 private:
  std::uint64_t feistel(std::uint64_t x) const {
    std::uint64_t l = x >> half_, r = x & mask_;
    for (const std::uint64_t k : keys_) {
      const std::uint64_t t = l ^ (splitmix64(r ^ k) & mask_);
      l = r;
      r = t;
    }
    return (l << half_) | r;
  }
  std::uint64_t n_;
  int half_ = 1;
  std::uint64_t mask_ = 1;
  std::uint64_t keys_[4] = {};
};

}  // namespace gridsph_emu::detail
