#pragma once
// Non-owning structure-of-arrays views of the particle sets and of a cell table, the same on CPU
// and GPU: raw pointers into std::vector storage (CPU) or device allocations (CUDA).
#include <cstdint>

#include "grid_frame.hpp"

namespace gridsph {

// Moving fluid particles, sorted by cell: particles of linear cell c are [start[c], start[c+1]).
template <class P, int D>
struct FluidView {
  using Real = typename P::Real;
  using Vel = typename P::Vel;
  using Coord = typename P::Coord;
  int n = 0;
  Coord* x[D];      // absolute coordinate, or offset in the cell (cell-relative policies)
  int32_t* cell[D]; // cell index per axis (cell-relative policies only; unused otherwise)
  Vel* v[D];        // velocity (the half-step velocity between steps)
  Real* a[D];       // acceleration of the last force evaluation
  Real* rho;        // summation density
  Real* p;          // pressure
  Real* dtc;        // per-particle time-step bound of the last force evaluation
  int32_t* lin;     // linear search cell of each particle
  uint32_t* id;     // stable particle id (input order), for output and tracking
};

// Fixed boundary particles, sorted once by cell.
template <class P, int D>
struct BoundaryView {
  using Coord = typename P::Coord;
  int n = 0;
  Coord* x[D];
  int32_t* cell[D];
};

// Start offsets of each cell's particles: start[c] .. start[c+1], size cell_count + 1.
struct CellTable {
  const int32_t* start = nullptr;
};

}  // namespace gridsph
