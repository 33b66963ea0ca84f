#include "cpu/cell_sort.hpp"

#include <omp.h>

#include <algorithm>

namespace gridsph {

void CellSorter::sort(const int32_t* keys, int n, int ncells, int threads,
                      std::vector<int32_t>& start, std::vector<int32_t>& perm) {
  // Chunking depends on the thread count, the result does not (stable order is unique).
  const int chunks = std::max(1, std::min(threads, n / 4096 + 1));
  hist_.assign(size_t(chunks) * size_t(ncells), 0);
  start.assign(size_t(ncells) + 1, 0);
  perm.resize(n);
  auto chunk_begin = [&](int c) { return int(int64_t(n) * c / chunks); };

#pragma omp parallel for schedule(static, 1) num_threads(chunks)
  for (int c = 0; c < chunks; ++c) {
    int32_t* h = hist_.data() + size_t(c) * ncells;
    for (int i = chunk_begin(c); i < chunk_begin(c + 1); ++i) ++h[keys[i]];
  }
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
    for (int i = chunk_begin(c); i < chunk_begin(c + 1); ++i) perm[h[keys[i]]++] = i;
  }
}

}  // namespace gridsph
