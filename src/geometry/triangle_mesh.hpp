#pragma once
// A triangle soup with shared vertices: what a mesh file holds once read (geometry/mesh_reader),
// in the file's own units until transformed (geometry/mesh_transform). Host code only; no
// dependency on the rest of gridsph, so the readers and queries can be tested on their own.
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace gridsph::geometry {

using P3 = std::array<double, 3>;

struct TriangleMesh {
  std::vector<P3> vertices;                     // welded: equal coordinates are one vertex
  std::vector<std::array<uint32_t, 3>> triangles;  // indices into vertices

  size_t size() const { return triangles.size(); }
  P3 corner(size_t t, int k) const { return vertices[triangles[t][size_t(k)]]; }
};

struct Bounds {
  P3 min{0, 0, 0}, max{0, 0, 0};
};

// The axis-aligned box around the vertices that triangles use ({0,0,0}s for an empty mesh).
Bounds bounds(const TriangleMesh& m);

// A mesh that cannot serve: unreadable, empty, open where a closed surface is needed. The text
// says why; the case reader adds the file and key.
struct MeshError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace gridsph::geometry
