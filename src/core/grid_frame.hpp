#pragma once
// The cell grid shared by the neighbour search and the computational-grid precision mode.
// Cells are cubes of edge cell_size (2h, the kernel support, plus a relative hair so that rounding
// of a pair distance can never make a pair that is two cells apart count as neighbours).
// Cell indices are counted from the domain's lower corner `origin`, so they stay small integers
// however far the domain lies from the coordinate origin. A process of a decomposed run holds
// the cells lo .. lo + n - 1 of that global numbering (its own block and a halo of one cell);
// a single process holds them all (lo = 0). Cell indices stored with particles are global, so a
// particle moves between processes unchanged; linear indices are local.
#include <cstdint>

#include "hd.hpp"
#include "vec.hpp"

namespace gridsph {

template <int D>
struct GridFrame {
  double origin[D];     // lower corner of the domain [m], absolute
  double cell_size;     // edge of one cell [m]
  double inv_cell_size;
  int n[D];             // cells per axis held here
  int lo[D] = {};       // global index of the first of them (0 for a single process)
  // Cells of the whole domain along a periodic axis ([domain] periodic), 0 on the others. The
  // period is a whole number of cells, so the image of a particle is its cell index moved by
  // period cells (exact in the computational grid), and a process holds a halo of one cell
  // beyond each end of such an axis (cells -1 and period), filled with the images.
  int period[D] = {};

  GRIDSPH_HD int64_t cell_count() const {
    int64_t c = 1;
    for (int d = 0; d < D; ++d) c *= n[d];
    return c;
  }
  // Cells with one index on the last axis (a row in 2D, a slab in 3D): the CPU's unit of work.
  GRIDSPH_HD int64_t cells_per_layer() const { return cell_count() / n[D - 1]; }
  // Linear index, x fastest, so the three x-neighbours of a cell are adjacent in memory and a
  // row of candidate cells is one contiguous particle range.
  GRIDSPH_HD int32_t linear(const Vec<D, int32_t>& c) const {
    int32_t l = c[D - 1] - lo[D - 1];
    for (int d = D - 2; d >= 0; --d) l = l * n[d] + (c[d] - lo[d]);
    return l;
  }
  GRIDSPH_HD Vec<D, int32_t> unlinear(int32_t l) const {
    Vec<D, int32_t> c;
    for (int d = 0; d < D; ++d) {
      c[d] = lo[d] + l % n[d];
      l /= n[d];
    }
    return c;
  }
  GRIDSPH_HD bool inside(const Vec<D, int32_t>& c) const {
    for (int d = 0; d < D; ++d)
      if (c[d] < lo[d] || c[d] >= lo[d] + n[d]) return false;
    return true;
  }
  GRIDSPH_HD int32_t first(int d) const { return lo[d]; }
  GRIDSPH_HD int32_t last(int d) const { return lo[d] + n[d] - 1; }
};

// A box of cells, lo .. hi inclusive per axis, global indices: the block a process owns.
template <int D>
struct CellBox {
  int lo[D];
  int hi[D];
  GRIDSPH_HD bool contains(const Vec<D, int32_t>& c) const {
    for (int d = 0; d < D; ++d)
      if (c[d] < lo[d] || c[d] > hi[d]) return false;
    return true;
  }
};

// Relative enlargement of the search cell over 2h (see above).
constexpr double kCellMargin = 1.0 / (1 << 20);

}  // namespace gridsph
