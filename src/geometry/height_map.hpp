#pragma once
// Height maps (bathymetry) as closed solids: an ESRI ASCII grid (.asc, the documented format:
// ncols, nrows, xllcorner|xllcenter, yllcorner|yllcenter, cellsize, optional NODATA_value, then
// nrows rows of ncols heights, the first row the northernmost, i.e. the largest y) read by this
// small reader, its heights joined into a surface and closed by four sides and a flat base
// `depth` below the lowest height, so that the inside tests and wall layers work as for a mesh.
#include <string>
#include <vector>

#include "geometry/triangle_mesh.hpp"

namespace gridsph::geometry {

struct HeightGrid {
  int nx = 0, ny = 0;          // points along x (columns) and y (rows)
  double x0 = 0, y0 = 0;       // the point (0, 0): the south-west corner's cell centre
  double cell = 1;
  std::vector<double> z;       // z[j * nx + i], j = 0 the southernmost row
};

// Throws MeshError naming the line and what is wrong (a missing or bad header key, fewer
// heights than ncols x nrows, a NODATA height: holes are not filled).
HeightGrid read_esri_ascii(const std::string& path);

// The closed solid under the surface, down to min(z) - depth (depth > 0).
TriangleMesh height_map_solid(const HeightGrid& g, double depth);

}  // namespace gridsph::geometry
