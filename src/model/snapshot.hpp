#pragma once
// Everything a frame, a gauge or a test needs of the particles at one instant, in double and in
// absolute coordinates (the case's origin included), whatever the solver's precision mode.
// 2D/1D cases leave the unused components 0 so VTK always sees 3-component vectors.
#include <cmath>
#include <cstdint>
#include <vector>

namespace gridsph {

struct Snapshot {
  int dim = 2;
  double t = 0;
  long long step = 0;
  size_t n_fluid = 0;                 // fluid particles come first
  size_t n_boundary = 0;              // then boundary particles
  std::vector<double> pos;            // 3 per particle [m]
  std::vector<double> vel;            // 3 per particle [m/s] (half-step velocity of the leapfrog)
  std::vector<double> rho;            // [kg/m^D]; boundary particles carry rho0
  std::vector<double> p;              // [Pa]; boundary particles carry 0
  std::vector<uint32_t> id;           // stable id: fluid 0..n_fluid-1 in input order, boundary after
  std::vector<uint8_t> type;          // 0 fluid, 1 boundary
  // The grid modes' own positions, which pos rounds: per particle its cell index (3, unused axes
  // 0) and its float offset from the cell's lower corner; pos = grid_origin + cell * cell_size +
  // offset, each axis in double. Empty in the modes that store absolute positions.
  std::vector<int32_t> cell;
  std::vector<float> offset;
  double grid_origin[3] = {0, 0, 0};
  double cell_size = 0;
  size_t size() const { return n_fluid + n_boundary; }  // the particles this process owns
  // |v| of particle k, the "speed" array of every frame format.
  double speed(size_t k) const {
    const double* v = &vel[3 * k];
    return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  }
};

}  // namespace gridsph
