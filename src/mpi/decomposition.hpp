#pragma once
// How a decomposed run cuts the search-cell grid into blocks, one per process: a Cartesian grid of
// dims[0] x dims[1] x dims[2] blocks of whole cells. The cut planes along each axis are shared by
// all blocks (a tensor decomposition), placed so that every slab between two planes holds about
// the same number of particles. Pure arithmetic, no MPI: `gridsph check --ranks N` prints it.
#include <array>
#include <string>
#include <vector>

namespace gridsph {

struct Decomposition {
  int dim = 1;
  int ranks = 1;
  int ncell[3] = {1, 1, 1};      // cells of the whole grid per axis
  int dims[3] = {1, 1, 1};       // blocks per axis, dims[0] * dims[1] * dims[2] = ranks
  std::vector<int> cuts[3];      // per axis dims + 1 planes: block i holds cells cuts[i] .. cuts[i + 1] - 1
  // Periodic axes: the cells of the axis (= ncell), 0 elsewhere. There the end blocks are
  // neighbours across the wrap (a block spanning the axis is its own), and every block holds a
  // halo cell on both sides (cells -1 and ncell at the ends, filled with periodic images).
  int period[3] = {0, 0, 0};
  // Halo cells per axis on each side with a neighbour: 1, the kernel's support (a search cell);
  // more where a scheme reads fluid further from a wall particle (mDBC's ghost node: the wall's
  // owner gathers around it, up to 2 |n| beyond the wall). Every block is at least this wide
  // (and at least two cells), so what a halo holds lies in the next block.
  int halo[3] = {1, 1, 1};
  int min_width(int axis) const { return halo[axis] > 2 ? halo[axis] : 2; }

  // Block coordinates of a rank (x fastest) and back; rank_at is -1 outside the grid of blocks.
  std::array<int, 3> coords(int rank) const;
  int rank_at(const std::array<int, 3>& c) const;
  // The cells a rank owns, lo .. hi inclusive per axis, and those it holds: owned plus a halo of
  // halo[axis] cells where a neighbour is (on both sides of a periodic axis).
  void owned(int rank, int lo[3], int hi[3]) const;
  void held(int rank, int lo[3], int hi[3]) const;
  // The neighbouring rank below (dir = -1) or above (+1) on an axis, or -1 at the domain's edge
  // (across the wrap of a periodic axis, the block at the other end).
  int neighbour(int rank, int axis, int dir) const;
  // The rank that owns a cell.
  int owner(const int cell[3]) const;

  std::string describe() const;  // "2 x 1 x 1 blocks, x cut at 27"
};

// Splits `ncell` among `ranks` blocks: the split minimising the cut area (in cells) among those
// that leave every block at least min_width cells wide per axis (two, or the halo), so slabs
// along the longest axis first; then the planes of each split axis from the particle counts per
// cell slab (slabs[a][i]: the particles in cell slab i of axis a). `halo`: the halo per axis (1
// when null). Throws std::invalid_argument when no split exists.
Decomposition decompose(int dim, const int ncell[3], const std::vector<double> slabs[3], int ranks,
                        const int* halo = nullptr);

// The cut planes that balance `slabs` over the same blocks, each plane moved from where it is by
// at most `max_step` cells toward its balanced place (dynamic load balancing in bounded steps).
Decomposition rebalance(const Decomposition& now, const std::vector<double> slabs[3], int max_step);

// max / mean of per-rank work (1 = balanced).
double imbalance(const std::vector<double>& work);

}  // namespace gridsph
