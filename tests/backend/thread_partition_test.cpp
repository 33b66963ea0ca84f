// The threads' shares of a CPU step (src/cpu/thread_partition.hpp): they cover every layer and
// every particle once, follow the measured speeds, and change nothing in the results: the sort
// gives the same order for any chunk bounds, and a run the same bits for 1 to 4 threads.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "cpu/cell_sort.hpp"
#include "cpu/thread_partition.hpp"

namespace gridsph {
namespace {

// A cell table of `layers` layers of `per_layer` cells with random counts (some empty).
std::vector<int32_t> random_table(int layers, int per_layer, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> u(0, 9);
  std::vector<int32_t> start(size_t(layers) * per_layer + 1, 0);
  for (size_t c = 0; c + 1 < start.size(); ++c) start[c + 1] = start[c] + (u(rng) < 3 ? 0 : u(rng));
  return start;
}

TEST(ThreadPartition, SharesCoverEveryLayerAndParticleOnce) {
  const int layers = 57, per_layer = 13;
  const auto start = random_table(layers, per_layer, 1);
  for (int T = 1; T <= 5; ++T) {
    cpu::ThreadPartition p(T);
    p.split(start.data(), per_layer, layers);
    EXPECT_EQ(p.layer_begin(0), 0);
    EXPECT_EQ(p.layer_begin(T), layers);
    EXPECT_EQ(p.first(0), 0);
    EXPECT_EQ(p.first(T), start.back());
    for (int t = 0; t < T; ++t) {
      EXPECT_LE(p.layer_begin(t), p.layer_begin(t + 1));
      EXPECT_EQ(p.first(t), start[size_t(p.layer_begin(t)) * per_layer]);  // the share's particles
    }
  }
}

TEST(ThreadPartition, SharesFollowTheMeasuredSpeed) {
  // Thread 1 runs at a third of thread 0's speed: after some steps thread 0 holds about 3/4.
  const int layers = 400, per_layer = 10;
  std::vector<int32_t> start(size_t(layers) * per_layer + 1);
  for (size_t c = 0; c < start.size(); ++c) start[c] = int32_t(5 * c);  // 5 per cell, uniform
  cpu::ThreadPartition p(2);
  const double speed[2] = {3e6, 1e6};
  for (int step = 0; step < 40; ++step) {
    p.split(start.data(), per_layer, layers);
    for (int t = 0; t < 2; ++t) p.add_seconds(t, double(p.first(t + 1) - p.first(t)) / speed[t]);
    p.update();
  }
  p.split(start.data(), per_layer, layers);
  const double share0 = double(p.first(1)) / double(p.first(2));
  EXPECT_NEAR(share0, 0.75, 0.01);
}

TEST(ThreadPartition, AShareWithoutParticlesKeepsItsWeight) {
  // All particles in the last layer: thread 0 gets none and is not measured; nothing breaks.
  const int layers = 8, per_layer = 4;
  std::vector<int32_t> start(size_t(layers) * per_layer + 1, 0);
  start.back() = 100;
  cpu::ThreadPartition p(2);
  for (int step = 0; step < 5; ++step) {
    p.split(start.data(), per_layer, layers);
    EXPECT_EQ(p.first(2), 100);
    for (int t = 0; t < 2; ++t)
      if (p.first(t + 1) > p.first(t)) p.add_seconds(t, 1e-3);
    p.update();
  }
}

TEST(ThreadPartition, EveryStageRunsOnEverySlotInTurn) {
  // Stage 2 of a slot reads what stage 1 of every slot wrote: the barrier between them.
  for (int T = 1; T <= 4; ++T) {
    std::vector<int> a(size_t(T), 0), b(size_t(T), 0);
    cpu::for_each_slot(
        T, [&](int t) { a[size_t(t)] = t + 1; },
        [&](int t) {
          int s = 0;
          for (int v : a) s += v;
          b[size_t(t)] = s;
        });
    for (int t = 0; t < T; ++t) EXPECT_EQ(b[size_t(t)], T * (T + 1) / 2) << "T=" << T;
  }
}

TEST(ThreadPartition, SortIsTheSameForAnyChunkBounds) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> u(0, 499);
  const int n = 30000, ncells = 500;
  std::vector<int32_t> keys(n);
  for (auto& k : keys) k = u(rng);
  CellSorter s;
  std::vector<int32_t> st_ref, p_ref;
  s.sort(keys.data(), n, ncells, 1, st_ref, p_ref);
  for (const std::vector<int32_t>& bounds : std::vector<std::vector<int32_t>>{
           {0, 1, n}, {0, n - 1, n}, {0, 12345, n}, {0, 0, n}, {0, 100, 20000, n}, {0, 7000, 7001, 29000, n}}) {
    std::vector<int32_t> st, p;
    const int T = int(bounds.size()) - 1;
    const int bad = s.sort_keyed([&](int i) { return keys[size_t(i)]; }, nullptr, n, ncells, T, st, p, &bounds);
    EXPECT_EQ(bad, -1);
    EXPECT_EQ(st, st_ref) << "bounds of " << T << " chunks";
    EXPECT_EQ(p, p_ref) << "bounds of " << T << " chunks";
  }
  // A key out of range is reported with any chunking.
  keys[20000] = ncells;
  keys[100] = -1;
  std::vector<int32_t> st, p;
  const std::vector<int32_t> bounds{0, 15000, n};
  EXPECT_EQ(s.sort_keyed([&](int i) { return keys[size_t(i)]; }, nullptr, n, ncells, 2, st, p, &bounds), 20000);
  EXPECT_EQ(s.sort_keyed([&](int i) { return keys[size_t(i)]; }, nullptr, n, ncells, 3, st, p), 20000);
}

}  // namespace
}  // namespace gridsph
