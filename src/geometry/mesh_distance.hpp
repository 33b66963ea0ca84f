#pragma once
// The nearest point of a mesh's surface to a query point, for the points within `radius` of it
// (a wall's layers): triangles binned on a uniform grid, each in the cells its box widened by
// the radius touches, so a query scans one cell. The vector to the nearest point is the gradient
// of the distance field times the distance: the wall normal mDBC needs (its ghost node's
// mirror), exact on the mesh (no voxel field in between).
#include <vector>

#include "geometry/triangle_mesh.hpp"

namespace gridsph::geometry {

// The point of triangle (a, b, c) nearest to p (Ericson, Real-Time Collision Detection, 5.1.5).
P3 closest_on_triangle(const P3& p, const P3& a, const P3& b, const P3& c);

class NearSurface {
 public:
  NearSurface(const TriangleMesh& m, double radius);

  // The nearest surface point q to p when |q - p| <= radius; false when none is that close.
  bool nearest(const P3& p, P3& q, double& distance) const;

 private:
  const TriangleMesh& mesh_;
  double radius_;
  P3 lo_{0, 0, 0};
  double cell_ = 1;
  int n_[3] = {1, 1, 1};
  std::vector<uint32_t> start_, tri_;  // CSR over cells
  bool cell_of(const P3& p, size_t& k) const;
};

}  // namespace gridsph::geometry
