#pragma once
// A closed mesh's lattice points: the fluid inside it, or a wall's layers on its solid side.
// The lattice is the case's: origin + (i + 0.5) dx on every axis, so mesh parts line up with
// each other and with boxes anchored on the same lattice. Rows along x are filled in parallel
// (OpenMP over z) and joined in order: the result does not depend on the thread count.
#include <cstdint>
#include <vector>

#include "geometry/triangle_mesh.hpp"

namespace gridsph::geometry {

struct Lattice {
  P3 origin{0, 0, 0};
  double dx = 1;
  int64_t count[3] = {0, 0, 0};  // points per axis (the domain's); indices 0 .. count - 1
  P3 point(int64_t i, int64_t j, int64_t k) const {
    return {origin[0] + (double(i) + 0.5) * dx, origin[1] + (double(j) + 0.5) * dx, origin[2] + (double(k) + 0.5) * dx};
  }
};

// Lattice points inside the closed mesh, ordered by z, then y, then x.
std::vector<P3> fill_inside(const TriangleMesh& m, const Lattice& l);

struct WallFill {
  std::vector<P3> points;
  // Per point: the vector to the nearest surface point (length: the distance), i.e. towards the
  // fluid side; the distance field's gradient times the distance, as mDBC's normals are.
  std::vector<P3> normals;
};
// Lattice points inside the closed mesh (its solid) within `thickness` of its surface.
WallFill fill_wall(const TriangleMesh& m, const Lattice& l, double thickness);

}  // namespace gridsph::geometry
