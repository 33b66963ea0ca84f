#pragma once
// Stable counting sort of particles by linear cell index, parallel and deterministic: each
// thread histograms a fixed contiguous chunk, offsets are scanned cell-major / chunk-minor, and
// each thread scatters its chunk in order. The resulting order is the unique stable order, so it
// is the same for any thread count. order_bins_by() then orders each cell's particles by id, so
// that the order is (cell, id): a function of the positions alone, not of the particles' history
// (the same in every process of a decomposed run, and on every backend).
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace gridsph {

class CellSorter {
 public:
  // keys[i] in [0, ncells). Fills start (ncells + 1 entries) and perm (new position k holds old
  // particle perm[k]).
  void sort(const int32_t* keys, int n, int ncells, int threads, std::vector<int32_t>& start,
            std::vector<int32_t>& perm) {
    sort_keyed([keys](int i) { return keys[i]; }, nullptr, n, ncells, threads, start, perm);
  }

  // The same, with the keys computed by key(i) inside the histogram pass (one pass over the
  // particles and one barrier fewer) and stored to keys_out when it is not null. A key outside
  // [0, ncells) is not sorted: the call returns the largest such i, or -1 when there is none
  // (start and perm are then complete).
  //
  // bounds (optional): the particle ranges of the threads, threads + 1 entries from 0 to n; chunk
  // c, run by thread c, is [bounds[c], bounds[c + 1]) (the caller's shares, so that each thread
  // reads the particles it last wrote). Without them, or when they do not cover n, equal chunks.
  template <class KeyFn>
  int sort_keyed(KeyFn&& key, int32_t* keys_out, int n, int ncells, int threads,
                 std::vector<int32_t>& start, std::vector<int32_t>& perm,
                 const std::vector<int32_t>* bounds = nullptr) {
    // Chunking depends on the thread count, the result does not (stable order is unique).
    const bool given = bounds && int(bounds->size()) == threads + 1 && bounds->front() == 0 && bounds->back() == n;
    const int chunks = given ? threads : std::max(1, std::min(threads, n / 4096 + 1));
    hist_.assign(size_t(chunks) * size_t(ncells), 0);
    start.assign(size_t(ncells) + 1, 0);
    perm.resize(size_t(n));
    if (!keys_out) keys_.resize(size_t(n));
    int32_t* const k = keys_out ? keys_out : keys_.data();
    auto chunk_begin = [&](int c) { return given ? (*bounds)[size_t(c)] : int(int64_t(n) * c / chunks); };
    int bad = -1;

#pragma omp parallel for schedule(static, 1) num_threads(chunks) reduction(max : bad)
    for (int c = 0; c < chunks; ++c) {
      int32_t* h = hist_.data() + size_t(c) * ncells;
      for (int i = chunk_begin(c); i < chunk_begin(c + 1); ++i) {
        const int32_t ki = key(i);
        k[i] = ki;
        if (ki >= 0 && ki < ncells) ++h[ki];
        else bad = std::max(bad, i);
      }
    }
    if (bad >= 0) return bad;
    // Exclusive scan, cell-major then chunk: hist becomes each chunk's write cursor per cell.
    int32_t run = 0;
    for (int cell = 0; cell < ncells; ++cell) {
      start[cell] = run;
      for (int c = 0; c < chunks; ++c) {
        int32_t& h = hist_[size_t(c) * ncells + cell];
        const int32_t cnt = h;
        h = run;
        run += cnt;
      }
    }
    start[ncells] = run;
#pragma omp parallel for schedule(static, 1) num_threads(chunks)
    for (int c = 0; c < chunks; ++c) {
      int32_t* h = hist_.data() + size_t(c) * ncells;
      for (int i = chunk_begin(c); i < chunk_begin(c + 1); ++i) perm[h[k[i]]++] = i;
    }
    return -1;
  }

  // Orders the particles of every bin of the last sort by key[perm[k]] (insertion sort: after
  // the first step a cell's particles arrive almost in order). Keys within a bin must differ.
  void order_bins_by(const uint32_t* key, const std::vector<int32_t>& start, std::vector<int32_t>& perm,
                     int threads) const {
    const int bins = int(start.size()) - 1;
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int c = 0; c < bins; ++c) order_bins_by(key, start, perm, c, c + 1);
  }
  // The same for the bins [bin_begin, bin_end) only, on the calling thread.
  static void order_bins_by(const uint32_t* key, const std::vector<int32_t>& start, std::vector<int32_t>& perm,
                            int bin_begin, int bin_end) {
    int32_t* const p = perm.data();
    for (int c = bin_begin; c < bin_end; ++c) {
      const int32_t b = start[size_t(c)], e = start[size_t(c) + 1];
      for (int32_t k = b + 1; k < e; ++k) {
        const int32_t v = p[k];
        const uint32_t kv = key[v];
        int32_t j = k - 1;
        for (; j >= b && key[p[j]] > kv; --j) p[j + 1] = p[j];
        p[j + 1] = v;
      }
    }
  }

 private:
  std::vector<int32_t> hist_;  // chunks x ncells
  std::vector<int32_t> keys_;  // the keys, when the caller keeps none
};

}  // namespace gridsph
