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

// `reader` on a file `name` holding `text` throws a MeshError whose message holds `part`.
void expect_mesh_error(HeightGrid (*reader)(const std::string&), const std::string& name, const std::string& text,
                       const std::string& part) {
  const auto p = write(name, text);
  try {
    reader(p.string());
    ADD_FAILURE() << name;
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
  std::filesystem::remove(p);
}

TEST(HeightMap, BadGridsAreMeshErrors) {
  const auto expect = [](const std::string& name, const std::string& text, const std::string& part) {
    expect_mesh_error(read_esri_ascii, name, text, part);
  };
  expect("empty.asc", "", "empty");
  expect("short.asc", "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n", "holds 3 heights");
  expect("nodata.asc", "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\nnodata_value -1\n1 2 -1 3\n", "NODATA");
  expect("key.asc", "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\nsize 1\n1 2 3 4\n", "unknown header key 'size'");
  expect("cell.asc", "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\n1 2 3 4\n", "cellsize");
  EXPECT_THROW(read_esri_ascii("/nonexistent/x.asc"), MeshError);
}

// The same slope as kSlope, as x, y, z points in a shuffled order with a header whose columns
// are not x, y, z first: the CSV reader gives the grid of the ESRI one.
TEST(HeightMap, CsvPointsMakeTheSameGridAsTheEsriFile) {
  std::string csv = "# the slope z = 0.1 x\nid, z, y, x\n";
  int id = 0;
  for (int j : {2, 0, 1})
    for (int i : {3, 1, 0, 2})
      csv += std::to_string(id++) + ", " + std::to_string(0.005 + 0.01 * i) + ", " + std::to_string(0.05 + 0.1 * j) +
             ", " + std::to_string(0.05 + 0.1 * i) + "\n";
  const auto pc = write("slope.csv", csv), pa = write("slope3.asc", kSlope);
  const HeightGrid c = read_xyz_csv(pc.string()), a = read_esri_ascii(pa.string());
  EXPECT_EQ(c.nx, a.nx);
  EXPECT_EQ(c.ny, a.ny);
  EXPECT_NEAR(c.x0, a.x0, 1e-12);
  EXPECT_NEAR(c.y0, a.y0, 1e-12);
  EXPECT_NEAR(c.cell_x, a.cell_x, 1e-12);
  EXPECT_NEAR(c.cell_y, a.cell_y, 1e-12);
  ASSERT_EQ(c.z.size(), a.z.size());
  for (size_t k = 0; k < c.z.size(); ++k) EXPECT_NEAR(c.z[k], a.z[k], 1e-12) << k;
  // Through read_mesh, by the extension: the same closed solid.
  const TriangleMesh m = read_mesh(pc.string(), 0.05);
  EXPECT_EQ(open_edges(m).count, 0u);
  EXPECT_NEAR(enclosed_volume(m), 0.3 * 0.2 * (0.015 + 0.05), 1e-9);
  std::filesystem::remove(pc);
  std::filesystem::remove(pa);
}

TEST(HeightMap, CsvWithoutHeaderAndUnequalSpacings) {
  const auto p = write("rect.csv", "0,0,1\n0.5,0,2\n0,0.25,3\n0.5,0.25,4\n1.0,0,5\n1.0,0.25,6\n");
  const HeightGrid g = read_xyz_csv(p.string());
  EXPECT_EQ(g.nx, 3);
  EXPECT_EQ(g.ny, 2);
  EXPECT_EQ(g.cell_x, 0.5);
  EXPECT_EQ(g.cell_y, 0.25);
  EXPECT_EQ(g.z[0], 1);
  EXPECT_EQ(g.z[2], 5);
  EXPECT_EQ(g.z[5], 6);
  std::filesystem::remove(p);
}

TEST(HeightMap, BadCsvGridsAreMeshErrors) {
  const auto expect = [](const std::string& name, const std::string& text, const std::string& part) {
    expect_mesh_error(read_xyz_csv, name, text, part);
  };
  expect("empty.csv", "", "empty");
  expect("comments.csv", "# nothing\n\n", "holds no point");
  expect("header.csv", "x,y,height\n0,0,1\n", "no 'z' column");
  expect("word.csv", "0,0,1\n1,0,abc\n", "line 2: 'abc' is not a finite number");
  expect("fields.csv", "0,0,1\n1,0\n", "line 2: 2 fields");
  expect("missing.csv", "0,0,1\n1,0,1\n0,1,1\n", "no height for the grid point (1.000000, 1.000000)");
  expect("twice.csv", "0,0,1\n1,0,1\n0,1,1\n1,1,1\n1,1,2\n", "line 5: a second height");
  expect("uneven.csv", "0,0,1\n1,0,1\n3,0,1\n0,1,1\n1,1,1\n3,1,1\n", "x values are not uniformly spaced");
  expect("line.csv", "0,0,1\n1,0,1\n", "fewer than 2 distinct y values");
  EXPECT_THROW(read_xyz_csv("/nonexistent/x.csv"), MeshError);
}

}  // namespace
}  // namespace gridsph::geometry
