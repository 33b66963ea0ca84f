#pragma once
// Mesh files -> TriangleMesh, through Assimp (Debian's libassimp-dev): STL (ASCII and binary),
// OBJ and PLY, and whatever else Assimp reads. Polygons are triangulated, every mesh of the file
// is merged into one soup, and vertices with bit-equal coordinates are welded so that the
// topology checks (geometry/mesh_checks) see the seams between triangles.
#include <string>

#include "geometry/triangle_mesh.hpp"

namespace gridsph::geometry {

// Whether this build reads meshes (Assimp was found when it was configured).
bool mesh_reading_available();

// Throws MeshError: file missing or unreadable, not a mesh Assimp knows, no triangle, a
// coordinate that is not finite; or, in a build without Assimp, that meshes cannot be read.
// A height map (.asc or .csv, geometry/height_map.hpp) needs no Assimp: it becomes the closed solid
// under its surface, `height_map_depth` below its lowest point.
TriangleMesh read_mesh(const std::string& path, double height_map_depth = 1.0);

// Assimp reads in a child process (its assertions abort on some malformed files), given this
// many seconds plus 1 s per 5 MB before it is killed and the file refused. Default 30.
void set_mesh_read_timeout(double seconds);

// Whether read_mesh reads `path` as a height map (by its extension, .asc or .csv).
bool is_height_map(const std::string& path);

}  // namespace gridsph::geometry
