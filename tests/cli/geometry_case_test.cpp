// [[geometry]] parts in case files: fluid, wall and void meshes through the reader and the
// particle builder, their errors (exit 2: InputError naming the file and the key), and the
// shipped mesh example.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "case/case_reader.hpp"
#include "case/geometry_parts.hpp"
#include "case/input_error.hpp"
#include "case/particle_builder.hpp"
#include "support/source_files.hpp"
#include "support/test_meshes.hpp"

namespace gridsph {
namespace {

using namespace gridsph::testing;

// A 3D case in `dir` (case.toml) with the [[geometry]] tables `parts` and, unless empty, `fluid`.
std::string case_text(const std::string& parts, const std::string& fluid = "") {
  return "[case]\ndimension = 3\n[domain]\nmin = [-0.2, -0.2, -0.2]\nmax = [0.2, 0.2, 0.2]\n"
         "[resolution]\ndx = 0.005\n[physics]\ngravity = [0.0, 0.0, -9.81]\n" + fluid + parts;
}

struct GeometryCase : ::testing::Test {
  std::filesystem::path dir;
  void SetUp() override {
    dir = temp_folder("geometry_case");
    write_stl_binary((dir / "sphere.stl").string(), icosphere(0.1, 5));
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  CaseConfig read(const std::string& text) const { return read_case_string(text, (dir / "case.toml").string()); }
  // Expects an InputError from reading and building `text` whose message holds every part.
  void expect_error(const std::string& text, const std::vector<std::string>& parts) const {
    try {
      build_setup(read(text));
      ADD_FAILURE() << "no InputError for:\n" << text;
    } catch (const InputError& e) {
      const std::string w = e.what();
      for (const auto& p : parts) EXPECT_NE(w.find(p), std::string::npos) << "'" << p << "' not in: " << w;
      EXPECT_EQ(e.file, (dir / "case.toml").string());
    }
  }
};

TEST_F(GeometryCase, SphereFluidVolumeWithinOnePercent) {
  const CaseConfig c = read(case_text("[[geometry]]\nname = \"ball\"\nfile = \"sphere.stl\"\nrole = \"fluid\"\n"));
  std::vector<GeometryPartReport> parts;
  const SolverSetup s = build_setup(c, &parts);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].name, "ball");
  EXPECT_EQ(parts[0].particles, s.n_fluid());
  const double exact = 4.0 / 3.0 * std::numbers::pi * 1e-3;
  EXPECT_NEAR(parts[0].particle_volume / exact, 1.0, 0.01);
  EXPECT_NEAR(parts[0].mesh_volume / exact, 1.0, 0.002);
}

TEST_F(GeometryCase, ScaleAndTranslatePlaceTheMesh) {
  // The sphere in millimetres (radius 100) scaled to metres, moved by 0.05 in x.
  write_obj((dir / "mm.obj").string(), icosphere(100, 3));
  const CaseConfig c = read(case_text("[[geometry]]\nfile = \"mm.obj\"\nscale = 0.001\ntranslate = [0.05, 0, 0]\n"
                                      "[[geometry]]\nfile = \"sphere.stl\"\nrole = \"void\"\n"));
  const SolverSetup s = build_setup(c);
  for (size_t i = 0; i < s.n_fluid(); ++i) {  // the moved ball less the unmoved one
    const double x = s.fluid_pos[3 * i], y = s.fluid_pos[3 * i + 1], z = s.fluid_pos[3 * i + 2];
    EXPECT_LT(std::hypot(x - 0.05, y, z), 0.1 + 1e-9);
    EXPECT_GE(std::hypot(x, y, z), 0.1 * 0.99);
  }
  EXPECT_GT(s.n_fluid(), 1000u);
}

// A fluid box clipped by a wall ball: the wall's layers inside the ball with normals pointing
// out to within 2 degrees, no fluid inside the ball, none within dx/2 of a wall particle.
TEST_F(GeometryCase, WallBallClipsTheFluidAndHasRadialNormals) {
  const CaseConfig c = read(case_text("[[geometry]]\nfile = \"sphere.stl\"\nrole = \"wall\"\nlayers = 3\n",
                                      "[[fluid]]\nmin = [-0.15, -0.15, -0.15]\nmax = [0.15, 0.15, 0.0]\n"));
  const SolverSetup s = build_setup(c);
  ASSERT_GT(s.n_boundary(), 0u);
  ASSERT_EQ(s.boundary_normal.size(), s.boundary_pos.size());
  double worst = 0;
  for (size_t i = 0; i < s.n_boundary(); ++i) {
    const double* p = &s.boundary_pos[3 * i];
    const double* n = &s.boundary_normal[3 * i];
    const double rp = std::hypot(p[0], p[1], p[2]), rn = std::hypot(n[0], n[1], n[2]);
    EXPECT_LT(rp, 0.1);
    EXPECT_GT(rp, 0.1 - 3 * 0.005 - 1e-4);
    const double cosine = (p[0] * n[0] + p[1] * n[1] + p[2] * n[2]) / (rp * rn);
    worst = std::max(worst, std::acos(std::min(1.0, cosine)) * 180 / std::numbers::pi);
  }
  EXPECT_LT(worst, 2.0);
  for (size_t i = 0; i < s.n_fluid(); ++i) {
    const double* p = &s.fluid_pos[3 * i];
    EXPECT_GT(std::hypot(p[0], p[1], p[2]), 0.1);
  }
}

// A [[wall]] box standing in a fluid box (a shelf across a water column) clips it: no fluid
// particle inside the box, where the fluid's lattice (offset by dx/2 from the wall's) would sit
// between its particles; the fluid outside it is all kept (the column minus the shelf's rows).
TEST_F(GeometryCase, WallBoxClipsTheFluidBoxItCrosses) {
  const std::string column = "[[fluid]]\nmin = [-0.1, -0.1, -0.1]\nmax = [0.1, 0.1, 0.1]\n";
  const SolverSetup plain = build_setup(read(case_text("", column)));
  const SolverSetup s = build_setup(read(case_text("[[wall]]\nmin = [-0.05, -0.05, 0.0]\nmax = [0.05, 0.05, 0.02]\n",
                                                   column)));
  ASSERT_GT(s.n_boundary(), 0u);
  const auto in_shelf = [](const double* p) {
    return p[0] >= -0.05 && p[0] <= 0.05 && p[1] >= -0.05 && p[1] <= 0.05 && p[2] >= 0.0 && p[2] <= 0.02;
  };
  size_t beside = 0;  // the plain column's points outside the shelf (those dx/2 from its faces too)
  for (size_t i = 0; i < plain.n_fluid(); ++i) beside += in_shelf(&plain.fluid_pos[3 * i]) ? 0 : 1;
  for (size_t i = 0; i < s.n_fluid(); ++i)
    EXPECT_FALSE(in_shelf(&s.fluid_pos[3 * i])) << s.fluid_pos[3 * i] << " " << s.fluid_pos[3 * i + 2];
  EXPECT_LT(beside, plain.n_fluid());
  EXPECT_EQ(s.n_fluid(), beside);
}

// A mesh wall overlapping a box tank's floor and another mesh wall: no two boundary particles
// closer than dx/2 (none share a point), and the tank's own particles all kept.
TEST_F(GeometryCase, OverlappingWallsShareNoPoint) {
  write_stl_binary((dir / "block.stl").string(), box_mesh({-0.05, -0.05, -0.13}, {0.05, 0.05, 0.0}));
  write_obj((dir / "block2.obj").string(), box_mesh({0.0, -0.05, -0.1}, {0.1, 0.05, -0.02}));
  const std::string tank = "[tank]\nmin = [-0.15, -0.15, -0.1]\nmax = [0.15, 0.15, 0.15]\n"
                           "[[fluid]]\nmin = [-0.15, -0.15, -0.1]\nmax = [0.15, 0.15, 0.0]\n";
  const SolverSetup alone = build_setup(read(case_text("", tank)));
  const SolverSetup s = build_setup(read(case_text(
      "[[geometry]]\nfile = \"block.stl\"\nrole = \"wall\"\n[[geometry]]\nfile = \"block2.obj\"\nrole = \"wall\"\n", tank)));
  ASSERT_GT(s.n_boundary(), alone.n_boundary());
  for (size_t i = 0; i < alone.boundary_pos.size(); ++i) EXPECT_EQ(s.boundary_pos[i], alone.boundary_pos[i]);
  double closest = 1e300;
  for (size_t i = 0; i < s.n_boundary(); ++i)
    for (size_t j = i + 1; j < s.n_boundary(); ++j) {
      double r2 = 0;
      for (int d = 0; d < 3; ++d) r2 += std::pow(s.boundary_pos[3 * i + d] - s.boundary_pos[3 * j + d], 2);
      closest = std::min(closest, r2);
    }
  EXPECT_GE(std::sqrt(closest), 0.5 * 0.005);
  EXPECT_LT(s.n_fluid(), alone.n_fluid());  // the blocks' solids hold no fluid
}

TEST_F(GeometryCase, ForceMeasureByPartName) {
  const std::string ball = "[[geometry]]\nname = \"ball\"\nfile = \"sphere.stl\"\nrole = \"wall\"\n";
  const std::string fluid = "[[fluid]]\nmin = [-0.15, -0.15, -0.15]\nmax = [0.15, 0.15, 0.0]\n";
  const CaseConfig c = read(case_text(ball + "[[measure.force]]\nname = \"f\"\ngeometry = \"ball\"\n", fluid));
  ASSERT_EQ(c.measures.forces.size(), 1u);
  EXPECT_NEAR(c.measures.forces[0].min[0], -0.1, 1e-6);
  EXPECT_NEAR(c.measures.forces[0].max[2], 0.1, 1e-6);
  expect_error(case_text(ball + "[[measure.force]]\nname = \"f\"\ngeometry = \"cube\"\n", fluid),
               {"measure.force[0].geometry", "names no [[geometry]] part"});
  expect_error(case_text(ball + "[[measure.force]]\nname = \"f\"\ngeometry = \"ball\"\nmin = [0, 0, 0]\n", fluid),
               {"measure.force[0].geometry", "either"});
}

TEST_F(GeometryCase, ErrorsNameTheFileAndKey) {
  auto with_file = [&](const std::string& f) { return case_text("[[geometry]]\nfile = \"" + f + "\"\n"); };
  expect_error(with_file("missing.stl"), {"geometry[0].file", "missing.stl", "cannot open"});
  { std::ofstream((dir / "empty.stl").string()); }
  expect_error(with_file("empty.stl"), {"geometry[0].file", "empty.stl", "empty"});
  { std::ofstream((dir / "junk.ply").string()) << "ply\nformat nonsense\n"; }
  expect_error(with_file("junk.ply"), {"geometry[0].file", "junk.ply"});
  TriangleMesh open = icosphere(0.1, 2);
  open.triangles.pop_back();
  write_stl_ascii((dir / "open.stl").string(), open);
  expect_error(with_file("open.stl"), {"geometry[0].file", "open.stl", "not closed", "3 open edges", "the first from ("});
  expect_error(case_text("[[geometry]]\nfile = \"sphere.stl\"\ntranslate = [0.15, 0, 0]\n"),
               {"geometry[0].translate", "does not lie inside the domain"});
  expect_error(case_text("[[geometry]]\nfile = \"sphere.stl\"\nrole = \"solid\"\n"), {"geometry[0].role", "\"wall\""});
  expect_error(case_text("[[geometry]]\nfile = \"sphere.stl\"\nlayers = 2\n"), {"geometry[0].layers", "wall part only"});
  expect_error(case_text("[[geometry]]\nfile = \"sphere.stl\"\nscale = 0\n"), {"geometry[0].scale", "> 0"});
  expect_error(case_text("[[geometry]]\nrole = \"wall\"\n"), {"geometry[0].file", "required"});
  expect_error(case_text("[[geometry]]\nfile = \"sphere.stl\"\nrole = \"wall\"\n"), {"no [[geometry]] part with role"});
  expect_error("[case]\ndimension = 2\n[domain]\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]\n[resolution]\ndx = 0.1\n"
               "[[fluid]]\nmin = [0.0, 0.0]\nmax = [0.5, 0.5]\n[[geometry]]\nfile = \"sphere.stl\"\n",
               {"geometry[0].file", "3D case"});
}

// The mistakes a mesh case can hold that are not the file's fault: a mesh of zero-area
// triangles, a part too thin for the lattice, fluid that reaches into a wall. A fluid mesh that
// ends at a wall's face, even on a lattice plane, is fine.
TEST_F(GeometryCase, DegenerateThinAndOverlappingPartsAreErrors) {
  TriangleMesh flat;  // collinear corners, each triangle twice: closed by its edges, no area
  flat.vertices = {{0, 0, 0}, {0.05, 0, 0}, {0.1, 0, 0}};
  flat.triangles = {{0, 1, 2}, {0, 2, 1}};
  write_stl_binary((dir / "flat.stl").string(), flat);
  expect_error(case_text("[[geometry]]\nfile = \"flat.stl\"\n"), {"geometry[0].file", "flat.stl", "degenerate",
                                                                  "all 2 triangles have zero area"});
  // 1 mm thick between the lattice planes z = -2.5 mm and 2.5 mm (dx = 5 mm).
  write_stl_binary((dir / "plate.stl").string(), box_mesh({-0.1, -0.1, 0.0}, {0.1, 0.1, 0.001}));
  const std::string fluid = "[[fluid]]\nmin = [-0.1, -0.1, 0.05]\nmax = [0.1, 0.1, 0.1]\n";
  expect_error(case_text("[[geometry]]\nname = \"plate\"\nfile = \"plate.stl\"\nrole = \"wall\"\n", fluid),
               {"geometry[0].file", "plate.stl", "the wall part 'plate' holds no lattice point at dx = 0.005"});
  // The ball of water half inside a wall block.
  write_stl_binary((dir / "block.stl").string(), box_mesh({0.0, -0.15, -0.15}, {0.15, 0.15, 0.15}));
  expect_error(case_text("[[geometry]]\nname = \"water\"\nfile = \"sphere.stl\"\n"
                         "[[geometry]]\nname = \"block\"\nfile = \"block.stl\"\nrole = \"wall\"\nlayers = 2\n"),
               {"geometry[0].file", "sphere.stl", "the fluid part 'water' overlaps the wall part 'block' (geometry[1])",
                "deeper than dx/2, the first at ("});
  // Water and wall meeting at x = 2.5 mm, a lattice plane: no overlap.
  write_stl_binary((dir / "left.stl").string(), box_mesh({-0.1, -0.1, -0.1}, {0.0025, 0.1, 0.1}));
  write_stl_binary((dir / "right.stl").string(), box_mesh({0.0025, -0.1, -0.1}, {0.1, 0.1, 0.1}));
  std::vector<GeometryPartReport> parts;
  const SolverSetup s = build_setup(read(case_text("[[geometry]]\nfile = \"left.stl\"\n[[geometry]]\n"
                                                   "file = \"right.stl\"\nrole = \"wall\"\nlayers = 2\n")),
                                    &parts);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_GT(s.n_fluid(), 0u);
  EXPECT_GT(parts[0].peak_mib, 0);
  EXPECT_EQ(parts[1].degenerate_triangles, 0u);
}

// A height map as CSV makes the same wall as the same heights as an ESRI grid.
TEST_F(GeometryCase, CsvHeightMapWallsLikeTheEsriGrid) {
  std::string csv = "x,y,z\n", asc = "ncols 5\nnrows 4\nxllcenter -0.1\nyllcenter -0.075\ncellsize 0.05\n";
  for (int j = 3; j >= 0; --j) {  // ESRI: the northernmost row first
    for (int i = 0; i < 5; ++i) {
      const double x = -0.1 + 0.05 * i, y = -0.075 + 0.05 * j, z = -0.1 + 0.2 * (x + 0.1) * (x + 0.1);
      csv += std::to_string(x) + "," + std::to_string(y) + "," + std::to_string(z) + "\n";
      asc += std::to_string(z) + (i < 4 ? " " : "\n");
    }
  }
  std::ofstream((dir / "bed.csv").string()) << csv;
  std::ofstream((dir / "bed.asc").string()) << asc;
  const std::string fluid = "[[fluid]]\nmin = [-0.1, -0.075, -0.05]\nmax = [0.1, 0.075, 0.0]\n";
  auto walls = [&](const std::string& file) {
    return build_setup(read(case_text("[[geometry]]\nfile = \"" + file + "\"\nrole = \"wall\"\nlayers = 2\n", fluid)));
  };
  const SolverSetup a = walls("bed.csv"), b = walls("bed.asc");
  EXPECT_GT(a.n_boundary(), 500u);
  EXPECT_EQ(a.n_boundary(), b.n_boundary());
  EXPECT_EQ(a.n_fluid(), b.n_fluid());
  for (size_t k = 0; k < a.boundary_pos.size(); ++k) ASSERT_NEAR(a.boundary_pos[k], b.boundary_pos[k], 1e-12) << k;
}

TEST_F(GeometryCase, WrittenCaseReadsBackWithTheAbsolutePath) {
  const CaseConfig c = read(case_text("[[geometry]]\nfile = \"sphere.stl\"\nrotate = [0, 0, 45]\n"));
  const std::string text = write_case_toml(c);
  const CaseConfig back = read_case_string(text, "/elsewhere/case.toml");
  ASSERT_EQ(back.geometry.size(), 1u);
  EXPECT_EQ(back.geometry[0].path, (dir / "sphere.stl").string());
  EXPECT_EQ(back.geometry[0].rotate[2], 45);
  EXPECT_EQ(build_setup(back).n_fluid(), build_setup(c).n_fluid());
}

}  // namespace
}  // namespace gridsph
