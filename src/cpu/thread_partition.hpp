#pragma once
// Which particles each CPU thread works on in a step: one contiguous share of the layers (rows
// of cells in 2D, slabs in 3D) per thread, and the same particles in every loop of the step.
//
// Why contiguous and the same in every loop: a loop that writes an array whose cache lines the
// other core holds pays an invalidation per line. With layers dealt out one at a time (dynamic)
// and the per-particle loops split in equal halves (static), every array of a step moved between
// the cores' caches several times per step; on the project's 2-vCPU machine that made the
// trivially parallel kick-drift loop 3 x more expensive on 2 threads than on one (perf, dsph2d).
// With one contiguous share per thread only the particles next to a share's edge are touched by
// both cores.
//
// Why sized by measured speed: the cores of a cloud machine do not run at the same speed (here
// about 1.35 x apart, and changing with the neighbours' load). Each thread times its share of
// the pair passes; the next step's shares are proportional to each thread's particles per second
// (smoothed), so both finish together and neither waits at the end of a loop.
//
// Results do not depend on the partition: the pair passes' accumulation order is fixed by the
// particle order alone (half_stencil.hpp), the per-particle loops are independent, and the
// reductions (min, integer sum) are exact in any order.
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace gridsph::cpu {

class ThreadPartition {
 public:
  explicit ThreadPartition(int threads = 1) { set_threads(threads); }

  void set_threads(int threads) {
    threads_ = std::max(1, threads);
    weight_.assign(size_t(threads_), 1.0);
    seconds_.assign(size_t(threads_), 0.0);
    layer_.assign(size_t(threads_) + 1, 0);
    first_.assign(size_t(threads_) + 1, 0);
  }
  int threads() const { return threads_; }

  // Shares of the layers for the cell table `start` (per_layer cells per layer, `layers`
  // layers), in proportion to the weights: thread t gets layers [layer_begin(t),
  // layer_begin(t + 1)) and the particles [first(t), first(t + 1)) that they hold.
  void split(const int32_t* start, int64_t per_layer, int layers) {
    const int32_t n = start[int64_t(layers) * per_layer];
    double total = 0;
    for (double w : weight_) total += w;
    layer_[0] = 0;
    double cum = 0;
    for (int t = 1; t < threads_; ++t) {
      cum += weight_[size_t(t - 1)];
      const double target = double(n) * cum / total;
      // the first layer boundary at or past the target particle count
      int lo = layer_[size_t(t - 1)], hi = layers;
      while (lo < hi) {
        const int mid = (lo + hi) / 2;
        if (double(start[int64_t(mid) * per_layer]) < target) lo = mid + 1;
        else hi = mid;
      }
      layer_[size_t(t)] = lo;
    }
    layer_[size_t(threads_)] = layers;
    for (int t = 0; t <= threads_; ++t) first_[size_t(t)] = start[int64_t(layer_[size_t(t)]) * per_layer];
  }
  int layer_begin(int t) const { return layer_[size_t(t)]; }
  int32_t first(int t) const { return first_[size_t(t)]; }
  // The particle bounds of the shares, threads() + 1 entries.
  const std::vector<int32_t>& bounds() const { return first_; }

  // Time thread t spent on its share of the pair passes this step (accumulated over passes).
  void add_seconds(int t, double s) { seconds_[size_t(t)] += s; }

  // New weights from this step's times: each thread's particles per second, smoothed over
  // steps so that one disturbed step does not throw the shares about; a thread that had no
  // particles keeps its weight. Then the times are cleared for the next step.
  void update() {
    double mean = 0;
    for (double w : weight_) mean += w;
    mean /= threads_;
    std::vector<double> speed(size_t(threads_), 0.0);
    double speed_sum = 0;
    int measured = 0;
    for (int t = 0; t < threads_; ++t) {
      const double n = double(first_[size_t(t) + 1] - first_[size_t(t)]);
      if (n > 0 && seconds_[size_t(t)] > 0) {
        speed[size_t(t)] = n / seconds_[size_t(t)];
        speed_sum += speed[size_t(t)];
        ++measured;
      }
    }
    if (measured == threads_ && speed_sum > 0) {
      for (int t = 0; t < threads_; ++t) {
        const double w = mean * threads_ * speed[size_t(t)] / speed_sum;  // same total as now
        weight_[size_t(t)] = std::max(kFloor * mean, (1 - kSmooth) * weight_[size_t(t)] + kSmooth * w);
      }
    }
    std::fill(seconds_.begin(), seconds_.end(), 0.0);
  }

 private:
  static constexpr double kSmooth = 0.25;  // weight of the newest step in the smoothed speed
  static constexpr double kFloor = 0.05;   // no share shrinks to nothing: it could not be measured
  int threads_ = 1;
  std::vector<double> weight_, seconds_;
  std::vector<int> layer_;
  std::vector<int32_t> first_;
};

// Runs each stage on every slot 0..T-1, stage after stage: thread t of a team of T runs stage(t)
// for each stage in turn, with a barrier between stages (one parallel region for all of them: a
// region costs about two barriers). Should the runtime give a smaller team, its first thread
// runs every slot of each stage in turn instead (the same work, not parallel).
template <class... Stages>
inline void for_each_slot(int T, Stages&&... stages) {
  auto serially = [T](auto& stage) {
    for (int t = 0; t < T; ++t) stage(t);
  };
  if (T <= 1) {
    (serially(stages), ...);
    return;
  }
#pragma omp parallel num_threads(T)
  {
    if (omp_get_num_threads() == T) {
      const int t = omp_get_thread_num();
      bool first = true;
      auto in_turn = [t, &first](auto& stage) {
        if (!first) {
#pragma omp barrier
        }
        first = false;
        stage(t);
      };
      (in_turn(stages), ...);
    } else if (omp_get_thread_num() == 0) {
      (serially(stages), ...);
    }
  }
}

// The same over the shares of a partition: stage(t) works on share t.
template <class... Stages>
inline void for_each_share(const ThreadPartition& p, Stages&&... stages) {
  for_each_slot(p.threads(), stages...);
}

}  // namespace gridsph::cpu
