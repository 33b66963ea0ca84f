#pragma once
// Placing a mesh in the case frame: p' = R (scale p) + translate, R the rotation about x, then
// y, then z by the given angles (degrees), as the case file's [[geometry]] keys give them.
#include "geometry/triangle_mesh.hpp"

namespace gridsph::geometry {

struct Placement {
  double scale = 1;            // e.g. 0.001 for a CAD mesh in millimetres
  P3 rotate_deg{0, 0, 0};      // about x, then y, then z, through the origin
  P3 translate{0, 0, 0};
};

// In place. A negative scale mirrors the mesh (its orientation flips; inside tests do not care).
void place(TriangleMesh& m, const Placement& p);

}  // namespace gridsph::geometry
