#include "geometry/height_map.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

namespace gridsph::geometry {

namespace {
std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

HeightGrid read_esri_ascii(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw MeshError("cannot open the height map (missing or unreadable)");
  if (in.peek() == std::ifstream::traits_type::eof()) throw MeshError("the height map file is empty (0 bytes)");
  HeightGrid g;
  double xll = NAN, yll = NAN, nodata = NAN;
  g.cell = NAN;  // required
  bool x_centre = false, y_centre = false;
  std::string line;
  int lineno = 0;
  // The header: "key value" lines until the first line that starts with a number.
  std::streampos data_start = in.tellg();
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key)) continue;
    if (std::isdigit(static_cast<unsigned char>(key[0])) || key[0] == '-' || key[0] == '+' || key[0] == '.') {
      --lineno;
      break;
    }
    data_start = in.tellg();
    double v;
    if (!(ls >> v)) throw MeshError("line " + std::to_string(lineno) + ": header key '" + key + "' has no number");
    key = lower(key);
    if (key == "ncols") g.nx = int(v);
    else if (key == "nrows") g.ny = int(v);
    else if (key == "xllcorner") xll = v;
    else if (key == "xllcenter") xll = v, x_centre = true;
    else if (key == "yllcorner") yll = v;
    else if (key == "yllcenter") yll = v, y_centre = true;
    else if (key == "cellsize") g.cell = v;
    else if (key == "nodata_value") nodata = v;
    else throw MeshError("line " + std::to_string(lineno) + ": unknown header key '" + key + "' (an ESRI ASCII grid has ncols, nrows, xllcorner or xllcenter, yllcorner or yllcenter, cellsize, NODATA_value)");
  }
  if (g.nx < 2 || g.ny < 2) throw MeshError("ncols and nrows must be given and at least 2");
  if (!std::isfinite(xll) || !std::isfinite(yll)) throw MeshError("xllcorner (or xllcenter) and yllcorner (or yllcenter) are required");
  if (!(g.cell > 0) || !std::isfinite(g.cell)) throw MeshError("cellsize must be given and > 0");
  if (double(g.nx) * double(g.ny) > 1e8) throw MeshError("more than 10^8 heights");
  g.x0 = x_centre ? xll : xll + g.cell / 2;
  g.y0 = y_centre ? yll : yll + g.cell / 2;
  in.clear();
  in.seekg(data_start);
  g.z.assign(size_t(g.nx) * size_t(g.ny), 0.0);
  for (int r = 0; r < g.ny; ++r)  // row r of the file is j = ny - 1 - r
    for (int i = 0; i < g.nx; ++i) {
      double v;
      if (!(in >> v))
        throw MeshError("holds " + std::to_string(r * g.nx + i) + " heights, ncols x nrows = " +
                        std::to_string(g.nx * g.ny) + " are needed");
      if (v == nodata) throw MeshError("a height is NODATA (row " + std::to_string(r + 1) + ", column " + std::to_string(i + 1) + "): holes are not filled");
      if (!std::isfinite(v)) throw MeshError("a height is not a finite number");
      g.z[size_t(g.ny - 1 - r) * size_t(g.nx) + size_t(i)] = v;
    }
  return g;
}

TriangleMesh height_map_solid(const HeightGrid& g, double depth) {
  TriangleMesh m;
  const double base = *std::min_element(g.z.begin(), g.z.end()) - depth;
  const uint32_t nx = uint32_t(g.nx), ny = uint32_t(g.ny), top = 0, bot = nx * ny;
  for (int pass = 0; pass < 2; ++pass)
    for (uint32_t j = 0; j < ny; ++j)
      for (uint32_t i = 0; i < nx; ++i)
        m.vertices.push_back({g.x0 + i * g.cell, g.y0 + j * g.cell, pass == 0 ? g.z[j * nx + i] : base});
  auto T = [&](uint32_t i, uint32_t j) { return top + j * nx + i; };
  auto B = [&](uint32_t i, uint32_t j) { return bot + j * nx + i; };
  // a b c d counter-clockwise seen from outside.
  auto quad = [&](uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    m.triangles.push_back({a, b, c});
    m.triangles.push_back({a, c, d});
  };
  for (uint32_t j = 0; j + 1 < ny; ++j)
    for (uint32_t i = 0; i + 1 < nx; ++i) {
      quad(T(i, j), T(i + 1, j), T(i + 1, j + 1), T(i, j + 1));  // surface, facing up
      quad(B(i, j), B(i, j + 1), B(i + 1, j + 1), B(i + 1, j));  // base, facing down
    }
  for (uint32_t i = 0; i + 1 < nx; ++i) {
    quad(B(i, 0), B(i + 1, 0), T(i + 1, 0), T(i, 0));                      // south, facing -y
    quad(B(i + 1, ny - 1), B(i, ny - 1), T(i, ny - 1), T(i + 1, ny - 1));  // north, facing +y
  }
  for (uint32_t j = 0; j + 1 < ny; ++j) {
    quad(B(0, j + 1), B(0, j), T(0, j), T(0, j + 1));                      // west, facing -x
    quad(B(nx - 1, j), B(nx - 1, j + 1), T(nx - 1, j + 1), T(nx - 1, j));  // east, facing +x
  }
  return m;
}

}  // namespace gridsph::geometry
