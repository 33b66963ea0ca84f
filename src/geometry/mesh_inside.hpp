#pragma once
// Inside and outside of a closed mesh by ray parity along x: the crossings of the line through
// (y, z) parallel to x, found among the triangles binned over (y, z). A lattice row is then one
// query and a walk along the sorted crossings, so filling costs a query per row, not per point.
//
// Watertight: the line's crossing with a triangle is decided by the signs of three edge
// functions of the projection onto (y, z), each computed from the edge's two corners alone, so
// the two triangles of a shared edge see exactly opposite values. A line through an edge or a
// corner (lattice points often lie in a mesh's planes) is given to one side by a fixed
// tie-breaking rule on the edge's direction: it crosses a seam once, never twice or not at all,
// and grazes a silhouette edge an even number of times. The mesh must be closed
// (geometry/mesh_checks open_edges == 0) for parity to mean inside.
#include <vector>

#include "geometry/triangle_mesh.hpp"

namespace gridsph::geometry {

class RowCrossings {
 public:
  explicit RowCrossings(const TriangleMesh& m);

  // The x of every crossing of the line {(x, y, z)}, sorted ascending (cleared first).
  void crossings(double y, double z, std::vector<double>& xs) const;
  // Whether p is inside: an odd number of crossings with x < p[0].
  bool inside(const P3& p) const;
  // For a row already queried: an odd number of the sorted crossings lie below x.
  static bool inside_row(const std::vector<double>& xs, double x);

 private:
  const TriangleMesh& mesh_;
  Bounds b_;
  int nu_ = 1, nv_ = 1;            // bins over y (u) and z (v)
  double du_ = 1, dv_ = 1;
  std::vector<uint32_t> start_;    // CSR: triangles of bin (iu, iv) are tri_[start_[k] .. start_[k+1])
  std::vector<uint32_t> tri_;
  int bin_u(double y) const;
  int bin_v(double z) const;
};

}  // namespace gridsph::geometry
