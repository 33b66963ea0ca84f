#pragma once
// Non-owning structure-of-arrays views of the particle sets and of a cell table, the same on CPU
// and GPU: raw pointers into host vectors (CPU) or device allocations (CUDA), one member per entry
// of the field list (particle_fields.hpp). A field the policy does not store is a null pointer.
#include <cstdint>

#include "grid_frame.hpp"
#include "particle_fields.hpp"

namespace gridsph {

// Moving fluid particles, sorted by cell: particles of linear cell c are [start[c], start[c+1]).
//   x     absolute coordinate, or offset in the cell (cell-relative policies)
//   cell  cell index per axis (cell-relative policies only)
//   v     velocity (the half-step velocity between steps)
//   a     acceleration of the last force evaluation
//   rho   summation density;  p  pressure
//   dtc   per-particle time-step bound of the last force evaluation
//   lin   linear search cell;  id  stable particle id (input order)
//   ghost 1 for a copy of a particle another process owns (a decomposed run's halo), else 0
template <class P, int D>
struct FluidView {
  using Real = typename P::Real;
  using Vel = typename P::Vel;
  using Coord = typename P::Coord;
  int n = 0;
#define GRIDSPH_MEMBER(name, type, vector, flags) FieldSlot<type*, vector, D> name{};
  GRIDSPH_FLUID_FIELDS(GRIDSPH_MEMBER)
#undef GRIDSPH_MEMBER
};

// Fixed boundary particles, sorted once by cell.
template <class P, int D>
struct BoundaryView {
  using Real = typename P::Real;
  using Vel = typename P::Vel;
  using Coord = typename P::Coord;
  int n = 0;
#define GRIDSPH_MEMBER(name, type, vector, flags) FieldSlot<type*, vector, D> name{};
  GRIDSPH_BOUNDARY_FIELDS(GRIDSPH_MEMBER)
#undef GRIDSPH_MEMBER
};

// Start offsets of each cell's particles: start[c] .. start[c+1], size cell_count + 1.
struct CellTable {
  const int32_t* start = nullptr;
};

}  // namespace gridsph
