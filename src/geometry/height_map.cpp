#include "geometry/height_map.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace gridsph::geometry {

namespace {
std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Either format's file, open and not empty (MeshError otherwise).
std::ifstream open_height_map(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw MeshError("cannot open the height map (missing or unreadable)");
  if (in.peek() == std::ifstream::traits_type::eof()) throw MeshError("the height map file is empty (0 bytes)");
  return in;
}
}  // namespace

HeightGrid read_esri_ascii(const std::string& path) {
  std::ifstream in = open_height_map(path);
  HeightGrid g;
  double xll = NAN, yll = NAN, nodata = NAN;
  double cell = NAN;  // required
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
    else if (key == "cellsize") cell = v;
    else if (key == "nodata_value") nodata = v;
    else throw MeshError("line " + std::to_string(lineno) + ": unknown header key '" + key + "' (an ESRI ASCII grid has ncols, nrows, xllcorner or xllcenter, yllcorner or yllcenter, cellsize, NODATA_value)");
  }
  if (g.nx < 2 || g.ny < 2) throw MeshError("ncols and nrows must be given and at least 2");
  if (!std::isfinite(xll) || !std::isfinite(yll)) throw MeshError("xllcorner (or xllcenter) and yllcorner (or yllcenter) are required");
  if (!(cell > 0) || !std::isfinite(cell)) throw MeshError("cellsize must be given and > 0");
  g.cell_x = g.cell_y = cell;
  if (double(g.nx) * double(g.ny) > 1e8) throw MeshError("more than 10^8 heights");
  g.x0 = x_centre ? xll : xll + cell / 2;
  g.y0 = y_centre ? yll : yll + cell / 2;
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

namespace {

// The comma-separated fields of a line, trimmed of blanks ("1, 2 ,3" -> "1", "2", "3").
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  auto push = [&] {
    const size_t a = cur.find_first_not_of(" \t\r"), b = cur.find_last_not_of(" \t\r");
    f.push_back(a == std::string::npos ? std::string() : cur.substr(a, b - a + 1));
    cur.clear();
  };
  for (char ch : line)
    if (ch == ',') push();
    else cur += ch;
  push();
  return f;
}

bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

// The distinct values of `v` (sorted), their uniform spacing, and each value's index on it;
// throws when the spacing is not uniform (to 1e-6 of a spacing: the digits a CSV keeps).
struct Axis {
  double first = 0, step = 0;
  int n = 0;
};
Axis uniform_axis(std::vector<double> v, const char* name) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  if (v.size() < 2) throw MeshError(std::string("the points have fewer than 2 distinct ") + name + " values: a grid needs 2 or more");
  Axis a{v.front(), (v.back() - v.front()) / double(v.size() - 1), int(v.size())};
  for (size_t k = 0; k < v.size(); ++k)
    if (std::abs(v[k] - (a.first + double(k) * a.step)) > 1e-6 * a.step)
      throw MeshError(std::string("the ") + name + " values are not uniformly spaced: " + std::to_string(v[k]) +
                      " is not on " + std::to_string(a.first) + " + k * " + std::to_string(a.step) +
                      " (a height map is a regular grid)");
  return a;
}

}  // namespace

HeightGrid read_xyz_csv(const std::string& path) {
  std::ifstream in = open_height_map(path);
  struct Point {
    double x, y, z;
    int line;
  };
  std::vector<Point> pts;
  size_t col[3] = {0, 1, 2};  // the x, y and z columns: the first three unless a header names them
  bool first = true;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const size_t a = line.find_first_not_of(" \t\r");
    if (a == std::string::npos || line[a] == '#') continue;  // blank lines and comments
    const std::vector<std::string> f = csv_fields(line);
    double v;
    if (first && !parse_number(f[0], v)) {  // a header
      const char* names[3] = {"x", "y", "z"};
      for (int d = 0; d < 3; ++d) {
        auto it = std::find_if(f.begin(), f.end(), [&](const std::string& s) { return lower(s) == names[d]; });
        if (it == f.end())
          throw MeshError("line " + std::to_string(lineno) + ": the header names no '" + names[d] +
                          "' column (a height map CSV has the columns x, y, z)");
        col[d] = size_t(it - f.begin());
      }
      first = false;
      continue;
    }
    first = false;
    Point p{0, 0, 0, lineno};
    double* out[3] = {&p.x, &p.y, &p.z};
    for (int d = 0; d < 3; ++d) {
      if (col[d] >= f.size())
        throw MeshError("line " + std::to_string(lineno) + ": " + std::to_string(f.size()) + " field" +
                        (f.size() == 1 ? "" : "s") + ", the x, y, z columns need " + std::to_string(col[d] + 1));
      if (!parse_number(f[col[d]], *out[d]))
        throw MeshError("line " + std::to_string(lineno) + ": '" + f[col[d]] + "' is not a finite number");
    }
    pts.push_back(p);
    if (pts.size() > size_t(1e8)) throw MeshError("more than 10^8 heights");
  }
  if (pts.empty()) throw MeshError("the height map holds no point");
  std::vector<double> xs, ys;
  for (const Point& p : pts) xs.push_back(p.x), ys.push_back(p.y);
  const Axis ax = uniform_axis(std::move(xs), "x"), ay = uniform_axis(std::move(ys), "y");
  HeightGrid g;
  g.nx = ax.n, g.ny = ay.n;
  g.x0 = ax.first, g.y0 = ay.first;
  g.cell_x = ax.step, g.cell_y = ay.step;
  g.z.assign(size_t(g.nx) * size_t(g.ny), NAN);
  for (const Point& p : pts) {
    const size_t i = size_t(std::lround((p.x - ax.first) / ax.step)), j = size_t(std::lround((p.y - ay.first) / ay.step));
    double& z = g.z[j * size_t(g.nx) + i];
    if (!std::isnan(z))
      throw MeshError("line " + std::to_string(p.line) + ": a second height for the point (" + std::to_string(p.x) +
                      ", " + std::to_string(p.y) + ")");
    z = p.z;
  }
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      if (std::isnan(g.z[size_t(j) * size_t(g.nx) + size_t(i)]))
        throw MeshError("no height for the grid point (" + std::to_string(g.x0 + i * g.cell_x) + ", " +
                        std::to_string(g.y0 + j * g.cell_y) + "): " + std::to_string(pts.size()) + " points for a " +
                        std::to_string(g.nx) + " x " + std::to_string(g.ny) + " grid (holes are not filled)");
  return g;
}

TriangleMesh height_map_solid(const HeightGrid& g, double depth) {
  TriangleMesh m;
  const double base = *std::min_element(g.z.begin(), g.z.end()) - depth;
  const uint32_t nx = uint32_t(g.nx), ny = uint32_t(g.ny), top = 0, bot = nx * ny;
  for (int pass = 0; pass < 2; ++pass)
    for (uint32_t j = 0; j < ny; ++j)
      for (uint32_t i = 0; i < nx; ++i)
        m.vertices.push_back({g.x0 + i * g.cell_x, g.y0 + j * g.cell_y, pass == 0 ? g.z[j * nx + i] : base});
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
