#pragma once
// A decomposition applied to a case: which particles each block holds. Pure, no MPI: the MPI run
// group cuts its shares with it, and `gridsph check --ranks N` prints the same shares before a
// run (blocks, particles and halo particles per rank, imbalance).
#include <cstdint>
#include <vector>

#include "model/solver_setup.hpp"
#include "mpi/decomposition.hpp"

namespace gridsph {

// The particles per cell slab of every axis of the whole run's grid, of the positions `pos`
// (`stride` values per particle: the dimension for a setup's, 3 for a snapshot's).
void particle_slabs(const SolverSetup& whole, const std::vector<double>& pos, int stride, std::vector<double> slabs[3]);

// The halo a decomposed run needs on `axis`, in cells: 1, or more under mdbc walls (their ghost
// nodes' reach along the axis, from the walls' normals).
int halo_cells(const SolverSetup& whole, int axis);

// The decomposition a run of `ranks` processes starts with (planes from the fluid particles, the
// halo from halo_cells).
Decomposition initial_decomposition(const SolverSetup& whole, int ranks);

// Block `rank`'s part of the whole case: the fluid particles of its owned cells, the boundary
// particles of its held cells (owned plus the halo: walls are fixed, so never exchanged), its
// grid (the held cells) and its owned box. `device` is left to the caller.
SolverSetup share_of(const SolverSetup& whole, const Decomposition& dec, int rank);

// What a block holds at the start.
struct RankShare {
  int rank = 0;
  int own_lo[3] = {0, 0, 0}, own_hi[3] = {0, 0, 0};  // owned cells, inclusive
  int64_t fluid = 0;       // fluid particles it owns
  int64_t halo_fluid = 0;  // fluid particles in its halo cells (the ghosts it receives)
  int64_t boundary = 0;    // boundary particles it holds (owned and halo cells)
};
std::vector<RankShare> plan_shares(const SolverSetup& whole, const Decomposition& dec);

}  // namespace gridsph
