#pragma once
// The case's [[geometry]] parts: each mesh loaded, placed in the case frame and checked (the
// reader calls load_part so that a bad mesh stops the case before anything is built), then its
// lattice points added to the boxes' ones by the particle builder.
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.hpp"
#include "model/case_config.hpp"

namespace gridsph {

// Why part `key` (a key of its [[geometry]] table: "file", "translate", ...) cannot be used.
struct PartError : std::runtime_error {
  std::string key;
  PartError(std::string key_, const std::string& why) : std::runtime_error(why), key(std::move(key_)) {}
};

// The placed mesh of part g. Throws PartError: file missing, unreadable, empty or no mesh; the
// surface not closed (the number of open edges and the first one's ends); every triangle of zero
// area (degenerate); the placed mesh not inside the domain. `degenerate`, when given, receives
// the count of zero-area triangles (an O(triangles) pass: counted once).
geometry::TriangleMesh load_part(const CaseConfig& c, const GeometrySpec& g, size_t* degenerate = nullptr);

// The lattice every part is filled on: domain.min + (i + 0.5) dx on each axis.
Vec3d geometry_lattice_origin(const CaseConfig& c);

// What one part contributed, for `gridsph check`.
struct GeometryPartReport {
  std::string name, role, file;
  size_t triangles = 0;
  size_t degenerate_triangles = 0;  // of zero area: never crossed, harmless unless all are
  size_t particles = 0;         // added by the part (fluid, wall), or removed by it (void)
  double mesh_volume = 0;       // enclosed by the mesh [m^3]
  double particle_volume = 0;   // particles * dx^3
  double seconds = 0;           // loading and filling
  double peak_mib = 0;          // the process' peak resident memory when the part was done
};

struct GeometryParticles {
  std::vector<Box> fluid_columns;  // per fluid part, its particles' extent (+- dx/2): the hydrostatic column's top
  std::vector<GeometryPartReport> parts;
};

// Adds the parts in the order of the file: walls append boundary points with their normals,
// fluid parts append the points not already fluid (a box or an earlier part); then fluid inside
// any wall's solid is dropped, and every particle inside a void part. Throws InputError (naming
// the case file and the part's key) where load_part would throw, where a fluid or wall part holds
// no lattice point, and where a fluid part reaches into a wall's solid deeper than dx/2.
GeometryParticles add_geometry_parts(const CaseConfig& c, std::vector<Vec3d>& fluid, std::vector<Vec3d>& boundary,
                                     std::vector<Vec3d>& normal);

}  // namespace gridsph
