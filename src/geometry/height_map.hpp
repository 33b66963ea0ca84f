#pragma once
// Height maps (bathymetry) as closed solids, read by two small readers of documented formats:
// - an ESRI ASCII grid (.asc: ncols, nrows, xllcorner|xllcenter, yllcorner|yllcenter, cellsize,
//   optional NODATA_value, then nrows rows of ncols heights, the first row the northernmost,
//   i.e. the largest y);
// - a CSV of x, y, z points on a regular grid (.csv, any order: what GIS tools export as "XYZ"),
//   with an optional header naming the x, y and z columns.
// The heights are joined into a surface and closed by four sides and a flat base `depth` below
// the lowest height, so that the inside tests and wall layers work as for a mesh.
#include <string>
#include <vector>

#include "geometry/triangle_mesh.hpp"

namespace gridsph::geometry {

struct HeightGrid {
  int nx = 0, ny = 0;          // points along x (columns) and y (rows)
  double x0 = 0, y0 = 0;       // the point (0, 0): the south-west corner's cell centre
  double cell_x = 1, cell_y = 1;  // spacing along x and y (equal in an ESRI grid)
  std::vector<double> z;       // z[j * nx + i], j = 0 the southernmost row
};

// Throws MeshError naming the line and what is wrong (a missing or bad header key, fewer
// heights than ncols x nrows, a NODATA height: holes are not filled).
HeightGrid read_esri_ascii(const std::string& path);

// Throws MeshError naming the line and what is wrong: a field that is not a number, a header
// without x, y and z columns, two points on one grid node, spacings that are not uniform, a
// grid node without a height (the first missing one's x and y).
HeightGrid read_xyz_csv(const std::string& path);

// The closed solid under the surface, down to min(z) - depth (depth > 0).
TriangleMesh height_map_solid(const HeightGrid& g, double depth);

}  // namespace gridsph::geometry
