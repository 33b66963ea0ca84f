#pragma once
// Candidate neighbours of a particle: the 3^D cells around its own. Because cells are numbered
// x fastest and particles are sorted by cell, the three x-adjacent cells of one row hold one
// contiguous particle range, so a particle scans 3^(D-1) ranges instead of 3^D cells.
#include <cstdint>

#include "grid_frame.hpp"
#include "hd.hpp"
#include "vec.hpp"

namespace gridsph {

template <int D>
struct RowRanges {
  static constexpr int kMax = D == 1 ? 1 : (D == 2 ? 3 : 9);
  int count;
  int32_t begin[kMax];
  int32_t end[kMax];
};

template <int D>
GRIDSPH_HD RowRanges<D> candidate_rows(const GridFrame<D>& g, const Vec<D, int32_t>& c,
                                       const int32_t* start) {
  RowRanges<D> r;
  r.count = 0;
  const int32_t x0 = gmax(c[0] - 1, 0);
  const int32_t x1 = gmin(c[0] + 1, g.n[0] - 1);
  const int rows = RowRanges<D>::kMax;
  for (int k = 0; k < rows; ++k) {
    Vec<D, int32_t> cc = c;
    int rem = k;
    bool ok = true;
    for (int d = 1; d < D; ++d) {
      cc[d] = c[d] + (rem % 3) - 1;
      rem /= 3;
      ok = ok && cc[d] >= 0 && cc[d] < g.n[d];
    }
    if (!ok) continue;
    cc[0] = x0;
    const int32_t lb = g.linear(cc);
    const int32_t le = lb + (x1 - x0);
    const int32_t b = start[lb];
    const int32_t e = start[le + 1];
    if (e > b) {
      r.begin[r.count] = b;
      r.end[r.count] = e;
      ++r.count;
    }
  }
  return r;
}

}  // namespace gridsph
