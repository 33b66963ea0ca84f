#pragma once
// What a mesh is, before it is filled: whether its surface is closed (an inside exists), its
// enclosed volume (for `gridsph check`'s comparison with the filled one), degenerate triangles.
#include <cstddef>

#include "geometry/triangle_mesh.hpp"

namespace gridsph::geometry {

struct OpenEdges {
  size_t count = 0;       // edges used by an odd number of triangles (1: a hole's rim)
  P3 first_a{0, 0, 0};    // the first such edge's ends (in the order of the triangles)
  P3 first_b{0, 0, 0};
};

// Edges of the welded mesh used by an odd number of triangles. Zero for a closed surface: then
// every line crosses it an even number of times, and inside (an odd number of crossings on
// either side) is well defined. Overlapping closed parts (a CAD assembly) stay closed.
OpenEdges open_edges(const TriangleMesh& m);

// The enclosed volume, |sum of signed tetrahedra (origin, triangle)|: exact for a closed,
// consistently oriented surface; meaningless for an open one.
double enclosed_volume(const TriangleMesh& m);

// Triangles of zero area (collinear or repeated corners); they are harmless for the fill
// (they are never crossed) but are counted for `gridsph check`.
size_t degenerate_triangles(const TriangleMesh& m);

}  // namespace gridsph::geometry
