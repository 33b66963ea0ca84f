#pragma once
// What a backend needs to start a run: the derived constants, the cell grid and the initial
// particles in double, absolute coordinates (the case's origin applied). Built from a CaseConfig
// by case/particle_builder; backends convert it once into their precision policy.
#include <string>
#include <vector>

#include "core/params.hpp"

namespace gridsph {

struct SolverSetup {
  int dim = 2;
  PhysicsParams physics;
  double grid_origin[3] = {0, 0, 0};  // lower corner of the domain, absolute [m]
  double cell_size = 0;               // the kernel's support (2h or 3h) (1 + kCellMargin) [m]
  int ncell[3] = {1, 1, 1};           // cells per axis held by this process (the whole domain: one process)
  int cell_lo[3] = {0, 0, 0};         // global index of its first cell per axis (0: one process)
  // The cells this process owns, lo .. hi inclusive per axis (global indices); the rest of its
  // cells are the halo of ghost particles. Default (hi < lo): all of them.
  int own_lo[3] = {0, 0, 0}, own_hi[3] = {-1, -1, -1};
  // Cells of the whole domain along each periodic axis ([domain] periodic), 0 on the others. A
  // process holds one halo cell beyond each end of a periodic axis (cell_lo = -1 there in a single
  // process); the whole run's setup (build_setup) holds just the domain's cells, and make_solver
  // gives a single process its halo (run/make_solver.cpp).
  int period[3] = {0, 0, 0};
  std::vector<double> fluid_pos;      // dim values per fluid particle [m]
  std::vector<double> fluid_vel;      // dim values per fluid particle [m/s]; empty: at rest
  std::vector<double> boundary_pos;   // dim values per boundary particle [m]
  // dim values per boundary particle: the vector to the nearest point of its wall's face [m]
  // (mDBC's ghost node is at x + 2 n); empty: zero.
  std::vector<double> boundary_normal;
  // Initial density per fluid particle (continuity density: the hydrostatic column) [kg/m^D];
  // empty: rho0 (a summation density is computed from positions anyway).
  std::vector<double> fluid_rho;
  int threads = 0;                    // OpenMP threads; 0: the runtime default
  int device = -1;                    // CUDA: the device of this process (a rank's local rank); -1: the current
  // Decomposed runs: each process's particles carry their global ids; fluid ids are below
  // n_fluid_total, boundary ids from it on. Empty / 0: ids in order (fluid 0 .. n-1, boundary n ..).
  std::vector<uint32_t> fluid_id, boundary_id;
  size_t n_fluid_total = 0;

  size_t n_fluid() const { return fluid_pos.size() / size_t(dim); }
  size_t n_boundary() const { return boundary_pos.size() / size_t(dim); }
};

}  // namespace gridsph
