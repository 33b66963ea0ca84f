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

#include "cpu/thread_partition.hpp"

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
    // hist_ is all zero between calls: each call clears what it wrote. So no stage walks the
    // whole cell table, only the range of keys in use [lo, hi]: in a tall tank that is mostly
    // empty (the fine dam break: 42,700 cells, the water in a few rows of them at rest) the
    // per-cell stages (zeroing, totals, scan) cost as much as the particle stages otherwise.
    if (hist_.size() != size_t(chunks) * size_t(ncells)) hist_.assign(size_t(chunks) * size_t(ncells), 0);
    start.resize(size_t(ncells) + 1);                // the scan and the fills write every entry
    perm.resize(size_t(n));
    if (!keys_out) keys_.resize(size_t(n));
    int32_t* const k = keys_out ? keys_out : keys_.data();
    auto chunk_begin = [&](int c) { return given ? (*bounds)[size_t(c)] : int(int64_t(n) * c / chunks); };
    // Four stages in one parallel region (slot c = chunk c): the histogram of each chunk and its
    // key range; each slot's share of the cells in use totalled over the chunks; the exclusive
    // scan of that share, cell-major then chunk, from the totals before it (hist becomes each
    // chunk's write cursor per cell), and the cells outside the range; the scatter of each chunk,
    // which then clears its histogram. The scan was serial before: at 15,000 cells and two
    // chunks it took 4 % of a 2-thread step (dsph2d).
    bad_.assign(size_t(chunks), -1);
    lo_.assign(size_t(chunks), ncells);
    hi_.assign(size_t(chunks), -1);
    total_.assign(size_t(chunks) + 1, 0);
    auto failed = [&] {  // read after the first stage's barrier only
      for (int c = 0; c < chunks; ++c)
        if (bad_[size_t(c)] >= 0) return true;
      return false;
    };
    // The range of keys in use over all chunks (after the first barrier); empty: lo > hi.
    auto range_lo = [&] { return *std::min_element(lo_.begin(), lo_.end()); };
    auto range_hi = [&] { return *std::max_element(hi_.begin(), hi_.end()); };
    auto cells_of = [&](int s) {
      const int lo = range_lo(), span = std::max(0, range_hi() + 1 - lo);
      return lo + int(int64_t(span) * s / chunks);
    };
    auto histogram = [&](int c) {
      int32_t* h = hist_.data() + size_t(c) * ncells;
      int bad = -1, lo = ncells, hi = -1;
      for (int i = chunk_begin(c); i < chunk_begin(c + 1); ++i) {
        const int32_t ki = key(i);
        k[i] = ki;
        if (ki >= 0 && ki < ncells) {
          ++h[ki];
          lo = std::min(lo, int(ki));
          hi = std::max(hi, int(ki));
        } else {
          bad = std::max(bad, i);
        }
      }
      bad_[size_t(c)] = bad;
      lo_[size_t(c)] = lo;
      hi_[size_t(c)] = hi;
    };
    auto totals = [&](int s) {
      if (failed()) return;
      const int cb = cells_of(s), ce = cells_of(s + 1);
      int32_t sum = 0;
      for (int c = 0; c < chunks; ++c) {
        const int32_t* h = hist_.data() + size_t(c) * ncells;
        for (int cell = cb; cell < ce; ++cell) sum += h[cell];
      }
      total_[size_t(s) + 1] = sum;
    };
    auto scan = [&](int s) {
      if (failed()) return;
      int32_t run = 0;
      for (int r = 0; r <= s; ++r) run += total_[size_t(r)];
      const int cb = cells_of(s), ce = cells_of(s + 1);
      if (s == 0) std::fill(start.begin(), start.begin() + cb, 0);  // before the range
      for (int cell = cb; cell < ce; ++cell) {
        start[size_t(cell)] = run;
        for (int c = 0; c < chunks; ++c) {
          int32_t& h = hist_[size_t(c) * ncells + cell];
          const int32_t cnt = h;
          h = run;
          run += cnt;
        }
      }
      if (s + 1 == chunks) std::fill(start.begin() + ce, start.end(), run);  // after it
    };
    auto scatter = [&](int c) {
      int32_t* h = hist_.data() + size_t(c) * ncells;
      if (failed()) {  // only the histogram wrote: its own range
        if (lo_[size_t(c)] <= hi_[size_t(c)]) std::fill(h + lo_[size_t(c)], h + hi_[size_t(c)] + 1, 0);
        return;
      }
      for (int i = chunk_begin(c); i < chunk_begin(c + 1); ++i) perm[h[k[i]]++] = i;
      std::fill(h + cells_of(0), h + cells_of(chunks), 0);  // the scan wrote the whole range
    };
    cpu::for_each_slot(chunks, histogram, totals, scan, scatter);
    int bad = -1;
    for (int c = 0; c < chunks; ++c) bad = std::max(bad, bad_[size_t(c)]);
    return bad;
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
    // Only the bins from the first non-empty one to the last: the empty ones at either end (the
    // air above the water) have nothing to order. start is non-decreasing, so two searches.
    if (bin_begin >= bin_end) return;
    const int32_t* const s = start.data();
    bin_begin = int(std::upper_bound(s + bin_begin, s + bin_end, s[bin_begin]) - s) - 1;
    bin_end = int(std::lower_bound(s + bin_begin, s + bin_end + 1, s[bin_end]) - s);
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
  std::vector<int32_t> hist_;  // chunks x ncells, all zero between calls
  std::vector<int32_t> keys_;  // the keys, when the caller keeps none
  std::vector<int> bad_;       // per chunk: the largest particle whose key is out of range, or -1
  std::vector<int> lo_, hi_;   // per chunk: its smallest and largest key in range (none: ncells, -1)
  std::vector<int32_t> total_;  // per slot of cells: its particles (total_[s + 1]), total_[0] = 0
};

}  // namespace gridsph
