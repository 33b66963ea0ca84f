// Height maps (src/geometry/height_map): the ESRI ASCII grid reader and the closed solid under
// the surface. No Assimp needed.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "geometry/height_map.hpp"
#include "geometry/lattice_fill.hpp"
#include "geometry/mesh_checks.hpp"
#include "geometry/mesh_reader.hpp"

namespace gridsph::geometry {
namespace {

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("gridsph_hm_" + name);
  std::ofstream(p) << text;
  return p;
}

// A slope z = 0.1 x over x = 0.05 .. 0.35, y = 0.05 .. 0.25 (cell centres, cellsize 0.1).
const char* kSlope =
    "ncols 4\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 0.1\nNODATA_value -9999\n"
    "0.005 0.015 0.025 0.035\n0.005 0.015 0.025 0.035\n0.005 0.015 0.025 0.035\n";

TEST(HeightMap, ReadsTheGridNorthRowFirst) {
  const auto p = write("slope.asc", "ncols 2\nnrows 2\nxllcenter 1\nyllcenter 2\ncellsize 0.5\n3 4\n1 2\n");
  const HeightGrid g = read_esri_ascii(p.string());
  EXPECT_EQ(g.nx, 2);
  EXPECT_EQ(g.ny, 2);
  EXPECT_EQ(g.x0, 1);
  EXPECT_EQ(g.y0, 2);
  EXPECT_EQ(g.z[0], 1);  // south-west: the last row's first height
  EXPECT_EQ(g.z[3], 4);  // north-east
  std::filesystem::remove(p);
}

TEST(HeightMap, SolidIsClosedWithTheRightVolume) {
  const auto p = write("slope2.asc", kSlope);
  const double depth = 0.05;
  const TriangleMesh m = read_mesh(p.string(), depth);  // by its extension, without Assimp
  EXPECT_EQ(open_edges(m).count, 0u);
  // Over 0.3 x 0.2: the mean height above the base (0.005 - depth) is 0.015 + depth.
  EXPECT_NEAR(enclosed_volume(m), 0.3 * 0.2 * (0.015 + depth), 1e-12);
  // Filled at dx = 0.01 from the corner (0.05, 0.05, base): the volume again, to the lattice.
  Lattice l;
  l.origin = {0.05, 0.05, 0.005 - depth};
  l.dx = 0.01;
  l.count[0] = 30, l.count[1] = 20, l.count[2] = 10;
  const auto pts = fill_inside(m, l);
  EXPECT_NEAR(double(pts.size()) * 1e-6, 0.3 * 0.2 * (0.015 + depth), 0.02 * enclosed_volume(m));
  std::filesystem::remove(p);
}

TEST(HeightMap, BadGridsAreMeshErrors) {
  auto expect = [](const std::string& name, const std::string& text, const std::string& part) {
    const auto p = write(name, text);
    try {
      read_esri_ascii(p.string());
      ADD_FAILURE() << name;
    } catch (const MeshError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
    std::filesystem::remove(p);
  };
  expect("empty.asc", "", "empty");
  expect("short.asc", "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n", "holds 3 heights");
  expect("nodata.asc", "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\nnodata_value -1\n1 2 -1 3\n", "NODATA");
  expect("key.asc", "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\nsize 1\n1 2 3 4\n", "unknown header key 'size'");
  expect("cell.asc", "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\n1 2 3 4\n", "cellsize");
  EXPECT_THROW(read_esri_ascii("/nonexistent/x.asc"), MeshError);
}

}  // namespace
}  // namespace gridsph::geometry
