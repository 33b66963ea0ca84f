// The mesh library (src/geometry): reading the four formats through Assimp, the topology and
// volume checks, the watertight inside test and the fills, on meshes made here.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstring>
#include <random>
#include <cmath>
#include <numbers>

#include "geometry/lattice_fill.hpp"
#include "geometry/mesh_checks.hpp"
#include "geometry/mesh_distance.hpp"
#include "geometry/mesh_inside.hpp"
#include "geometry/mesh_reader.hpp"
#include "geometry/mesh_transform.hpp"
#include "support/test_meshes.hpp"

namespace gridsph::geometry {
namespace {

using namespace gridsph::testing;

// The lattice o + (i + 0.5) dx covering [lo, hi] on every axis.
Lattice lattice_over(double lo, double hi, double dx) {
  Lattice l;
  l.origin = {lo, lo, lo};
  l.dx = dx;
  for (int d = 0; d < 3; ++d) l.count[d] = int64_t(std::floor((hi - lo) / dx));
  return l;
}

TEST(GeometryMesh, ReadsStlBinaryAsciiObjAndPly) {
  const auto dir = temp_folder("mesh_formats");
  const TriangleMesh s = icosphere(0.1, 3);
  write_stl_binary((dir / "s.stl").string(), s);
  write_stl_ascii((dir / "a.stl").string(), s);
  write_obj((dir / "s.obj").string(), s);
  write_ply((dir / "s.ply").string(), s);
  const double v = enclosed_volume(s);
  for (const char* f : {"s.stl", "a.stl", "s.obj", "s.ply"}) {
    SCOPED_TRACE(f);
    const TriangleMesh m = read_mesh((dir / f).string());
    EXPECT_EQ(m.size(), s.size());
    EXPECT_EQ(m.vertices.size(), s.vertices.size());  // welded back to the shared vertices
    EXPECT_EQ(open_edges(m).count, 0u);
    EXPECT_NEAR(enclosed_volume(m), v, 1e-6 * v);  // binary STL holds floats
  }
  std::filesystem::remove_all(dir);
}

TEST(GeometryMesh, BadFilesAreMeshErrors) {
  const auto dir = temp_folder("mesh_bad");
  EXPECT_THROW(read_mesh((dir / "missing.stl").string()), MeshError);
  { std::ofstream((dir / "empty.stl").string()); }
  try {
    read_mesh((dir / "empty.stl").string());
    ADD_FAILURE();
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  }
  { std::ofstream((dir / "garbage.stl").string()) << "this is not a mesh at all\n\x01\x02"; }
  EXPECT_THROW(read_mesh((dir / "garbage.stl").string()), MeshError);
  // A binary STL cut short in its triangles.
  write_stl_binary((dir / "cut.stl").string(), icosphere(1, 2));
  std::filesystem::resize_file(dir / "cut.stl", 84 + 50 * 10 + 7);
  EXPECT_THROW(read_mesh((dir / "cut.stl").string()), MeshError);
  std::filesystem::remove_all(dir);
}

// Truncated, bit-flipped and garbage files in every format, and a binary STL whose header claims
// 2^31 triangles: read_mesh returns a mesh or throws MeshError, never crashes or allocates the
// claimed size (issue 29's robustness; scripts/sanitize.sh runs it under ASan and UBSan).
TEST(GeometryMesh, MutatedFilesAreReadOrRefusedCleanly) {
  const auto dir = temp_folder("mesh_fuzz");
  set_mesh_read_timeout(1);  // some garbage PLYs send Assimp into an endless loop
  const TriangleMesh s = icosphere(0.1, 1);
  write_stl_binary((dir / "b.stl").string(), s);
  write_stl_ascii((dir / "a.stl").string(), s);
  write_obj((dir / "o.obj").string(), s);
  write_ply((dir / "p.ply").string(), s);
  std::mt19937_64 rng(29);
  int read = 0, refused = 0;
  for (const char* name : {"b.stl", "a.stl", "o.obj", "p.ply"}) {
    std::ifstream in((dir / name).string(), std::ios::binary);
    const std::string orig((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (int k = 0; k < 30; ++k) {
      std::string t = orig;
      switch (k % 3) {
        case 0: t.resize(rng() % t.size()); break;                                   // truncated
        case 1: for (int f = 0; f < 8; ++f) t[rng() % t.size()] = char(rng()); break;  // bytes changed
        default: t = t.substr(0, 90) + std::string(200, char(rng()));                // garbage after the start
      }
      const auto p = dir / (std::to_string(k) + "_" + name);
      std::ofstream(p.string(), std::ios::binary) << t;
      try {
        const TriangleMesh m = read_mesh(p.string());
        for (const P3& v : m.vertices) ASSERT_TRUE(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]));
        ++read;
      } catch (const MeshError&) {
        ++refused;
      }
    }
  }
  std::string huge(84, '\0');
  const uint32_t n = 1u << 31;
  std::memcpy(&huge[80], &n, 4);
  std::ofstream((dir / "huge.stl").string(), std::ios::binary) << huge << std::string(50 * 3, '\0');
  EXPECT_THROW(read_mesh((dir / "huge.stl").string()), MeshError);
  std::printf("%d mutated meshes read, %d refused\n", read, refused);
  EXPECT_GT(refused, 0);
  set_mesh_read_timeout(30);
  std::filesystem::remove_all(dir);
}

TEST(GeometryMesh, OpenEdgesOfASphereWithAHole) {
  TriangleMesh s = icosphere(1, 2);
  EXPECT_EQ(open_edges(s).count, 0u);
  s.triangles.pop_back();
  const OpenEdges o = open_edges(s);
  EXPECT_EQ(o.count, 3u);
  EXPECT_NEAR(std::hypot(o.first_a[0], o.first_a[1], o.first_a[2]), 1.0, 1e-12);  // a vertex of the hole
}

TEST(GeometryMesh, PlacementScalesRotatesTranslates) {
  TriangleMesh m = box_mesh({0, 0, 0}, {1000, 2000, 3000});  // millimetres
  place(m, Placement{0.001, {0, 0, 90}, {1, 0, 0}});
  const Bounds b = bounds(m);
  EXPECT_NEAR(b.min[0], -1.0, 1e-12);  // y -> -x after 90 degrees about z, then + 1
  EXPECT_NEAR(b.max[0], 1.0, 1e-12);
  EXPECT_NEAR(b.max[1], 1.0, 1e-12);
  EXPECT_NEAR(b.max[2], 3.0, 1e-12);
}

// Analytic volume within 1 % at 20 lattice points per radius (issue 29's fill accuracy).
TEST(GeometryMesh, SphereFillVolumeWithinOnePercent) {
  const double R = 0.1, dx = R / 20;
  const TriangleMesh s = icosphere(R, 5, {0.0013, -0.0007, 0.0021});  // off the lattice's symmetry
  const auto pts = fill_inside(s, lattice_over(-0.2, 0.2, dx));
  const double exact = 4.0 / 3.0 * std::numbers::pi * R * R * R;
  const double err = double(pts.size()) * dx * dx * dx / exact - 1;
  RecordProperty("sphere_volume_error", std::to_string(err));
  std::printf("sphere: %zu points, volume error %+.4f %% (mesh %+.4f %%)\n", pts.size(), 100 * err,
              100 * (enclosed_volume(s) / exact - 1));
  EXPECT_LT(std::abs(err), 0.01);
}

TEST(GeometryMesh, TorusFillVolumeWithinOnePercent) {
  const double R = 0.2, r = 0.1, dx = r / 20;
  const TriangleMesh t = torus(R, r, 256, 128);
  const auto pts = fill_inside(t, lattice_over(-0.31, 0.31, dx));
  const double exact = 2 * std::numbers::pi * std::numbers::pi * R * r * r;
  const double err = double(pts.size()) * dx * dx * dx / exact - 1;
  std::printf("torus: %zu points, volume error %+.4f %%\n", pts.size(), 100 * err);
  EXPECT_LT(std::abs(err), 0.01);
}

// A box mesh fills exactly the lattice points of the box. Its faces lie between lattice points
// here but its edges and diagonals lie in rows: such rows cross it once, or not at all, and never
// leak along x (a missed or doubled crossing would fill the row beyond the box).
TEST(GeometryMesh, BoxMeshFillsLikeABoxEvenThroughItsEdges) {
  const double dx = 0.1;
  const Lattice l = lattice_over(-1.0, 1.0, dx);  // points -0.95, -0.85, ...
  // x faces between points; y, z faces through rows (-0.45 and 0.45 are lattice coordinates), so
  // the x faces' diagonals (y = z) and the edges y, z = +-0.45 run along lattice rows.
  const TriangleMesh b = box_mesh({-0.5, -0.45, -0.45}, {0.5, 0.45, 0.45});
  const auto pts = fill_inside(b, l);
  std::map<std::pair<long, long>, int> rows;
  for (const P3& p : pts) {
    EXPECT_GT(p[0], -0.5);
    EXPECT_LT(p[0], 0.5);
    EXPECT_GE(p[1], -0.45 - 1e-12);
    EXPECT_LE(p[1], 0.45 + 1e-12);
    ++rows[{std::lround(p[1] / dx * 2), std::lround(p[2] / dx * 2)}];
  }
  for (const auto& [k, n] : rows) EXPECT_EQ(n, 10) << "row " << k.first << ", " << k.second;  // a row is all in or all out
  // The interior rows (y, z in -0.35 .. 0.35: 8 x 8) at least; the boundary rows go by the tie rule.
  EXPECT_GE(rows.size(), 64u);
  EXPECT_LE(rows.size(), 100u);
  // Rotated by 30 degrees about x: the diagonals no longer in rows, the same rule gives a closed fill.
  TriangleMesh r = b;
  place(r, Placement{1, {30, 0, 0}, {0, 0, 0}});
  for (const P3& p : fill_inside(r, l)) EXPECT_LT(std::abs(p[0]), 0.5);
}

// A box cut into 2 x 2 x 2 boxes along lattice planes, each filled on its own (an assembly of
// touching parts): every lattice point of the big box, those on the cuts included, belongs to
// exactly one part. The cut perpendicular to x (the rows' direction) once gave about 2 % of its
// points to both parts or to neither: the crossing's x, a weighted mean of three equal x's, did
// not round back to the plane's x (bench/geometry/README.md, box8).
TEST(GeometryMesh, TouchingBoxesOnLatticePlanesShareEveryPointOnce) {
  const Lattice l = lattice_over(0.0, 1.9, 0.1);
  const int64_t lo = 2, cut = 8, hi = 15;  // lattice indices: the big box's faces and the cuts
  std::map<std::array<long, 3>, int> claims;
  for (int part = 0; part < 8; ++part) {
    int64_t a[3], b[3];
    for (int d = 0; d < 3; ++d) {
      const bool upper = (part >> d) & 1;
      a[d] = upper ? cut : lo, b[d] = upper ? hi : cut;
    }
    // Corners on lattice points, bit for bit as the lattice computes them.
    const TriangleMesh box = box_mesh(l.point(a[0], a[1], a[2]), l.point(b[0], b[1], b[2]));
    for (const P3& p : fill_inside(box, l))
      ++claims[{std::lround(p[0] / l.dx - 0.5), std::lround(p[1] / l.dx - 0.5), std::lround(p[2] / l.dx - 0.5)}];
  }
  size_t on_cuts = 0;
  for (int64_t i = lo + 1; i < hi; ++i)
    for (int64_t j = lo + 1; j < hi; ++j)
      for (int64_t k = lo + 1; k < hi; ++k) {
        const auto it = claims.find({long(i), long(j), long(k)});
        EXPECT_EQ(it == claims.end() ? 0 : it->second, 1) << i << " " << j << " " << k;
        on_cuts += (i == cut || j == cut || k == cut);
      }
  EXPECT_EQ(on_cuts, 12u * 12 * 12 - 11u * 11 * 11);
}

TEST(GeometryMesh, ClosestPointOnATriangle) {
  const P3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  auto near = [&](P3 p, P3 q) {
    const P3 r = closest_on_triangle(p, a, b, c);
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(r[d], q[d], 1e-15);
  };
  near({0.2, 0.2, 1}, {0.2, 0.2, 0});  // above the face
  near({-1, -1, 0}, a);                // beyond a corner
  near({0.5, -1, 0.3}, {0.5, 0, 0});   // beyond an edge
  near({1, 1, 0}, {0.5, 0.5, 0});      // beyond the hypotenuse
}

// A ball as a wall: its layers inside, each with the vector to the surface as its normal, within
// 2 degrees of the analytic (radial) normal at 20 points per radius (issue 29).
TEST(GeometryMesh, WallNormalsWithinTwoDegreesOnASphere) {
  const double R = 0.1, dx = R / 20, thick = 3 * dx;
  const TriangleMesh s = icosphere(R, 5);
  const WallFill w = fill_wall(s, lattice_over(-0.2, 0.2, dx), thick);
  ASSERT_FALSE(w.points.empty());
  double worst = 0, worst_depth = 0;
  for (size_t i = 0; i < w.points.size(); ++i) {
    const P3& p = w.points[i];
    const P3& n = w.normals[i];
    const double rp = std::hypot(p[0], p[1], p[2]), rn = std::hypot(n[0], n[1], n[2]);
    ASSERT_LT(rp, R);  // inside the solid
    EXPECT_LE(rn, thick + 1e-12);
    worst_depth = std::max(worst_depth, R - rp);
    const double cosine = (p[0] * n[0] + p[1] * n[1] + p[2] * n[2]) / (rp * rn);
    worst = std::max(worst, std::acos(std::min(1.0, cosine)) * 180 / std::numbers::pi);
    EXPECT_NEAR(rn, R - rp, 0.002 * R);  // the distance to the surface (the mesh is within 0.1 % of the sphere)
  }
  std::printf("sphere wall: %zu points, worst normal error %.3f degrees\n", w.points.size(), worst);
  EXPECT_LT(worst, 2.0);
  EXPECT_LT(worst_depth, thick + 0.002 * R);
  // Every lattice point of the shell R - thick < r < R (less the mesh's sag) is a wall point.
  size_t shell = 0;
  const Lattice l = lattice_over(-0.2, 0.2, dx);
  for (int64_t k = 0; k < l.count[2]; ++k)
    for (int64_t j = 0; j < l.count[1]; ++j)
      for (int64_t i = 0; i < l.count[0]; ++i) {
        const P3 p = l.point(i, j, k);
        const double r = std::hypot(p[0], p[1], p[2]);
        shell += r < R - 0.002 * R && r > R - thick + 0.002 * R;
      }
  EXPECT_GE(w.points.size(), shell);
}

// Issue 29's speed target: 10^7 particles from a 10^5-triangle mesh in under 60 s on 2 cores.
// Disabled (a second or more, and 240 MB): run it with --gtest_also_run_disabled_tests.
TEST(GeometryMesh, DISABLED_FillTenMillionFromAHundredThousandTriangles) {
  const TriangleMesh s = icosphere(1.0, 6);  // 81,920 triangles
  const double dx = 1.0 / 133.7;             // 4/3 pi (R/dx)^3 = 1.0e7
  const auto t0 = std::chrono::steady_clock::now();
  const auto pts = fill_inside(s, lattice_over(-1.01, 1.01, dx));
  const double fill = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto t1 = std::chrono::steady_clock::now();
  const WallFill w = fill_wall(s, lattice_over(-1.01, 1.01, dx), 3 * dx);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  std::printf("fill: %zu points from %zu triangles in %.2f s; wall: %zu points (3 layers) in %.2f s\n", pts.size(),
              s.size(), fill, w.points.size(), wall);
  EXPECT_GT(pts.size(), 9'900'000u);
  EXPECT_LT(fill, 60.0);
}

}  // namespace
}  // namespace gridsph::geometry
