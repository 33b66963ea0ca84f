// Issue 29, measured: gridsph's own inside test and wall distances (src/geometry: ray parity per
// lattice row, nearest point within a radius) against CGAL (AABB tree, Side_of_triangle_mesh,
// closest_point) and OpenVDB (meshToLevelSet, its sign and gradient), on procedural meshes
// scored against their analytic shapes. One run = one method on one mesh at one resolution, so
// that each process's peak memory is that method's alone; run_all.sh runs the matrix.
//
//   sdf_compare --header
//   sdf_compare --x-face-check
//   sdf_compare ours|cgal|openvdb sphere|sphere_hole|sphere_pinhole|sphere_crack|torus|box|box8 coarse|fine [ref_dir]
//
// coarse: dx = R/20 (20 particles per sphere radius); fine: dx for about 10^7 lattice points in
// the mesh's bounding box (the speed test). Threads: OMP_NUM_THREADS (OpenVDB's TBB is held to
// the same count). The open spheres are compared point by point with the closed sphere's
// classification by the same method, read from ref_dir (written by the closed sphere's run).
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <numbers>
#include <string>

#include "geometry/lattice_fill.hpp"
#include "geometry/mesh_checks.hpp"
#include "geometry/mesh_inside.hpp"
#include "sdf_common.hpp"

namespace sdfbench {
namespace {

using gridsph::geometry::Lattice;

constexpr double kPi = std::numbers::pi;
constexpr double kR = 1.0;               // sphere radius, torus major radius
constexpr double kTube = 0.5;            // torus minor radius
constexpr double kCrack = 1e-3 * kR;     // width of the unwelded seam of sphere_crack
constexpr double kHoleDeg = 10.0;        // angular radius of sphere_hole's missing cap
constexpr double kPinholeDeg = 1.0;      // sphere_pinhole's: a few triangles, as a bad CAD export loses

Span fastest(Span a, Span b) { return {std::min(a.real, b.real), std::min(a.cpu, b.cpu)}; }
Span operator+(Span a, Span b) { return {a.real + b.real, a.cpu + b.cpu}; }
std::string seconds(Span s) {
  char b[64];
  std::snprintf(b, sizeof b, "%.3f (%.3f)", s.real, s.cpu);
  return b;
}
std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string one;
  f >> one;
  return one;
}
double maxrss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}
double dot(const P3& a, const P3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const P3& a) { return std::sqrt(dot(a, a)); }

// ---- meshes ---------------------------------------------------------------------------------

// A UV sphere about the origin, axis z, outward-oriented: nt latitude bands, np columns,
// 2 np (nt - 1) triangles. The seam is the column boundary at phi = 0 (the +x half of y = 0).
// crack: the seam's vertices (poles excepted) are duplicated and the copies, used by the last
// column, moved to phi = -kCrack/R: a slit of width kCrack at the equator, open in topology
// (unwelded) and in geometry. hole_deg > 0: the triangles whose centroid lies within hole_deg
// of (1, 1, 1)/sqrt(3) are removed, a direction no method's axes favour.
TriangleMesh uv_sphere(int nt, int np, bool crack, double hole_deg) {
  TriangleMesh m;
  auto ring = [&](int k, int j) { return uint32_t(1 + (k - 1) * np + j); };  // k = 1 .. nt - 1
  m.vertices.push_back({0, 0, kR});
  for (int k = 1; k < nt; ++k) {
    const double th = kPi * k / nt;
    for (int j = 0; j < np; ++j) {
      const double ph = 2 * kPi * j / np;
      m.vertices.push_back({kR * std::sin(th) * std::cos(ph), kR * std::sin(th) * std::sin(ph), kR * std::cos(th)});
    }
  }
  const uint32_t south = uint32_t(m.vertices.size());
  m.vertices.push_back({0, 0, -kR});
  std::vector<uint32_t> seam_copy(size_t(nt), 0);
  if (crack)
    for (int k = 1; k < nt; ++k) {
      const double th = kPi * k / nt, ph = -kCrack / kR;
      seam_copy[size_t(k)] = uint32_t(m.vertices.size());
      m.vertices.push_back({kR * std::sin(th) * std::cos(ph), kR * std::sin(th) * std::sin(ph), kR * std::cos(th)});
    }
  // Column j's right-hand vertex: the seam copy for the last column of a cracked sphere.
  auto right = [&](int k, int j) {
    if (j + 1 < np) return ring(k, j + 1);
    return crack ? seam_copy[size_t(k)] : ring(k, 0);
  };
  for (int j = 0; j < np; ++j) {
    m.triangles.push_back({0, ring(1, j), right(1, j)});
    for (int k = 1; k + 1 < nt; ++k) {
      m.triangles.push_back({ring(k, j), ring(k + 1, j), right(k + 1, j)});
      m.triangles.push_back({ring(k, j), right(k + 1, j), right(k, j)});
    }
    m.triangles.push_back({ring(nt - 1, j), south, right(nt - 1, j)});
  }
  if (hole_deg > 0) {
    const double c = std::cos(hole_deg * kPi / 180), s = 1 / std::sqrt(3.0);
    std::erase_if(m.triangles, [&](const std::array<uint32_t, 3>& t) {
      P3 g{0, 0, 0};
      for (uint32_t i : t)
        for (int d = 0; d < 3; ++d) g[d] += m.vertices[i][d];
      return (g[0] + g[1] + g[2]) * s / norm(g) > c;
    });
  }
  return m;
}

// A torus about z (major radius kR, tube kTube), outward-oriented, 2 nu nv triangles.
TriangleMesh torus(int nu, int nv) {
  TriangleMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * kPi * i / nu, v = 2 * kPi * j / nv, w = kR + kTube * std::cos(v);
      m.vertices.push_back({w * std::cos(u), w * std::sin(u), kTube * std::sin(v)});
    }
  auto at = [&](int i, int j) { return uint32_t((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

// An axis-aligned box whose faces lie on lattice planes: corners at lattice indices lo..hi,
// every vertex a lattice point (computed by the lattice's own formula, so bit for bit equal),
// faces split into quads of `step` lattice spacings and those into two triangles. Rows of the
// lattice then run through the faces' planes, edges and vertices: the case issue 29 asks about.
TriangleMesh lattice_box(const Grid& g, const int64_t lo[3], const int64_t hi[3], int64_t step) {
  TriangleMesh m;
  std::map<std::array<int64_t, 3>, uint32_t> welded;
  auto vertex = [&](std::array<int64_t, 3> ijk) {
    auto [it, added] = welded.try_emplace(ijk, uint32_t(m.vertices.size()));
    if (added) m.vertices.push_back(g.point(ijk[0], ijk[1], ijk[2]));
    return it->second;
  };
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      const int a = (d + 1) % 3, b = (d + 2) % 3;  // (a, b, d) right-handed: a x b = +d
      for (int64_t u = lo[a]; u < hi[a]; u += step)
        for (int64_t v = lo[b]; v < hi[b]; v += step) {
          auto corner = [&](int64_t uu, int64_t vv) {
            std::array<int64_t, 3> ijk{};
            ijk[size_t(d)] = side ? hi[d] : lo[d];
            ijk[size_t(a)] = std::min(uu, hi[a]);
            ijk[size_t(b)] = std::min(vv, hi[b]);
            return vertex(ijk);
          };
          const uint32_t p = corner(u, v), q = corner(u + step, v), r = corner(u + step, v + step), s = corner(u, v + step);
          if (side)  // the +d face: counter-clockwise seen from outside
            m.triangles.push_back({p, q, r}), m.triangles.push_back({p, r, s});
          else
            m.triangles.push_back({p, r, q}), m.triangles.push_back({p, s, r});
        }
    }
  return m;
}

// ---- the analytic shapes ----------------------------------------------------------------------

struct Shape {
  enum Kind { Sphere, Torus, Box } kind = Sphere;
  int64_t lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};  // Box: lattice index range of its corners
  double volume(const Grid& g) const {
    if (kind == Sphere) return 4.0 / 3.0 * kPi * kR * kR * kR;
    if (kind == Torus) return 2 * kPi * kPi * kR * kTube * kTube;
    return double(hi[0] - lo[0]) * double(hi[1] - lo[1]) * double(hi[2] - lo[2]) * g.dx * g.dx * g.dx;
  }
  // Signed distance (negative inside) and outward normal; sphere and torus only.
  double sdf(const P3& p, P3* normal = nullptr) const {
    P3 v = p;
    if (kind == Torus) {
      const double rho = std::hypot(p[0], p[1]);
      v = {p[0] - kR * p[0] / rho, p[1] - kR * p[1] / rho, p[2]};
    }
    const double len = norm(v);
    if (normal) *normal = {v[0] / len, v[1] / len, v[2] / len};
    return len - (kind == Torus ? kTube : kR);
  }
  // The box's side of lattice point (i, j, k), exactly: 1 inside, 0 on a face, -1 outside.
  int box_side(int64_t i, int64_t j, int64_t k) const {
    const int64_t c[3] = {i, j, k};
    int s = 1;
    for (int d = 0; d < 3; ++d) {
      if (c[d] < lo[d] || c[d] > hi[d]) return -1;
      if (c[d] == lo[d] || c[d] == hi[d]) s = 0;
    }
    return s;
  }
};

// ---- gridsph's own method, as the solver calls it ---------------------------------------------

Result run_ours(const TriangleMesh& m, const Grid& g, double thickness) {
  Result r;
  Lattice l;
  l.origin = g.origin, l.dx = g.dx;
  for (int d = 0; d < 3; ++d) l.count[d] = g.n[d];
  // fill_inside builds its RowCrossings itself; building one alone gives that share.
  Stopwatch clock;
  { const gridsph::geometry::RowCrossings rows(m); }
  r.build_time = clock.lap();
  const std::vector<P3> in = gridsph::geometry::fill_inside(m, l);
  r.inside_time = clock.lap();
  auto index = [&](const P3& p) {
    int64_t c[3];
    for (int d = 0; d < 3; ++d) c[d] = std::llround((p[d] - g.origin[d]) / g.dx - 0.5);
    return g.index(c[0], c[1], c[2]);
  };
  r.inside.assign(g.size(), 0);
  for (const P3& p : in) r.inside[index(p)] = 1;
  clock.lap();
  const gridsph::geometry::WallFill w = gridsph::geometry::fill_wall(m, l, thickness);
  r.layer_time = clock.lap();
  for (const P3& p : w.points) r.wall_index.push_back(index(p));
  r.wall_vec = w.normals;
  const auto open = gridsph::geometry::open_edges(m);
  r.open_report = open.count ? "open: open_edges " + std::to_string(open.count) : "closed";
  return r;
}

Result run(const std::string& method, const TriangleMesh& m, const Grid& g, double thickness) {
  if (method == "ours") return run_ours(m, g, thickness);
  if (method == "cgal") return run_cgal(m, g, thickness);
  if (method == "openvdb") return run_openvdb(m, g, thickness);
  throw std::runtime_error("unknown method " + method);
}

// ---- the case: mesh, analytic shape and lattice ------------------------------------------------

struct Case {
  TriangleMesh mesh;
  Shape shape;
  Grid grid;
};

Case make_case(const std::string& name, bool fine) {
  Case c;
  const double pad = 2;  // lattice points beyond the bounds on each side, in dx
  auto centred = [&](Grid& g, const double ext[3], double dx) {
    g.dx = dx;
    for (int d = 0; d < 3; ++d) {
      g.n[d] = 2 * int64_t(std::ceil((ext[d] / 2) / dx + pad));
      g.origin[d] = -double(g.n[d] / 2) * dx;
    }
  };
  if (name.rfind("sphere", 0) == 0) {
    c.shape.kind = Shape::Sphere;
    const double ext[3] = {2 * kR, 2 * kR, 2 * kR};
    centred(c.grid, ext, fine ? 2 * kR / std::cbrt(1e7) : kR / 20);
    // Shift y so that the lattice row y = -kCrack/4 exists: it runs through sphere_crack's slit
    // (the +x half of y in [-kCrack, 0]) wherever the slit is wider than kCrack/4. All three
    // spheres share the lattice, so that the open ones compare point by point with the closed.
    c.grid.origin[1] -= 0.5 * c.grid.dx + 0.25 * kCrack;
    c.grid.n[1] += 1;
    c.mesh = uv_sphere(224, 224, name == "sphere_crack",
                       name == "sphere_hole" ? kHoleDeg : name == "sphere_pinhole" ? kPinholeDeg : 0);
  } else if (name == "torus") {
    c.shape.kind = Shape::Torus;
    const double ext[3] = {2 * (kR + kTube), 2 * (kR + kTube), 2 * kTube};
    centred(c.grid, ext, fine ? std::cbrt(ext[0] * ext[1] * ext[2] / 1e7) : kR / 20);
    c.mesh = torus(400, 125);
  } else if (name == "box" || name == "box8") {
    c.shape.kind = Shape::Box;
    const double ext[3] = {1.6 * kR, 1.4 * kR, 1.2 * kR};
    centred(c.grid, ext, fine ? std::cbrt(ext[0] * ext[1] * ext[2] / 1e7) : kR / 20);
    for (int d = 0; d < 3; ++d) {
      c.shape.lo[d] = int64_t(pad);
      c.shape.hi[d] = c.grid.n[d] - 1 - int64_t(pad);
    }
    c.mesh = lattice_box(c.grid, c.shape.lo, c.shape.hi, 2);
  } else {
    throw std::runtime_error("unknown mesh " + name);
  }
  return c;
}

// The mesh's largest departure from its analytic surface (twice the worst triangle centroid's):
// lattice points closer than this to the analytic surface may rightly fall on either side.
double mesh_tolerance(const Case& c) {
  if (c.shape.kind == Shape::Box) return 0;
  double t = 0;
  for (size_t i = 0; i < c.mesh.size(); ++i) {
    P3 g{0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) g[d] += c.mesh.corner(i, k)[d] / 3;
    t = std::max(t, std::abs(c.shape.sdf(g)));
  }
  return 2 * t;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

void header() {
  std::printf(
      "| mesh | method | dx | lattice points | threads | build s (cpu) | inside s (cpu) | wall s (cpu) | peak RSS MB (own) | inside "
      "points | volume err %% | misclassified (beyond mesh tol / all) | wall points (analytic) | normal err deg mean / "
      "max | distance err max /dx | changed vs closed sphere | open mesh reported | notes |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
}

// The box cut into 2 x 2 x 2 boxes along lattice planes, each filled on its own: a lattice
// point of the big box's interior on a cut belongs to several boxes, and a fill of touching
// parts wants each such point exactly once (no doubled, no missing particle).
int bench_box8(const std::string& method, bool fine) {
  const Case c = make_case("box8", fine);
  const Grid& g = c.grid;
  const int64_t* lo = c.shape.lo;
  const int64_t* hi = c.shape.hi;
  int64_t cut[3];
  for (int d = 0; d < 3; ++d) cut[d] = (lo[d] + hi[d]) / 2;
  std::vector<uint8_t> claims(g.size(), 0);
  Span build, in;
  size_t triangles = 0;
  for (int part = 0; part < 8; ++part) {
    int64_t a[3], b[3];
    for (int d = 0; d < 3; ++d) {
      const bool upper = (part >> d) & 1;
      a[d] = upper ? cut[d] : lo[d];
      b[d] = upper ? hi[d] : cut[d];
    }
    const TriangleMesh m = lattice_box(g, a, b, 2);
    triangles += m.size();
    const Result r = run(method, m, g, 3 * g.dx);
    build = build + r.build_time, in = in + r.inside_time;
    for (size_t i = 0; i < g.size(); ++i) claims[i] += r.inside[i];
  }
  size_t count[3] = {0, 0, 0}, on_cuts = 0;  // interior points claimed 0, 1, more times
  for (int64_t k = lo[2] + 1; k < hi[2]; ++k)
    for (int64_t j = lo[1] + 1; j < hi[1]; ++j)
      for (int64_t i = lo[0] + 1; i < hi[0]; ++i) {
        const int n = claims[g.index(i, j, k)];
        ++count[std::min(n, 2)];
        // SDF_VERBOSE: where the wrong claims are, relative to the cuts (0 = on the cut).
        if (n != 1 && std::getenv("SDF_VERBOSE"))
          std::fprintf(stderr, "claims %d at cut offsets (%lld, %lld, %lld)\n", n, (long long)(i - cut[0]),
                       (long long)(j - cut[1]), (long long)(k - cut[2]));
        on_cuts += i == cut[0] || j == cut[1] || k == cut[2];
      }
  std::printf("| box8 (8 x ~%zu tri) | %s | %.5g | %zu | %d | %s | %s | - | - | - | - | %zu / %zu | - | - | - | - | - | "
              "of the big box's interior points: %zu claimed once, %zu twice or more, %zu never (%zu lie on the cuts); load %s |\n",
              triangles / 8, method.c_str(), g.dx, g.size(), omp_get_max_threads(), seconds(build).c_str(),
              seconds(in).c_str(), count[0] + count[2],
              count[0] + count[2], count[1], count[2], count[0], on_cuts, load_average().c_str());
  return 0;
}

// Why box8's cut perpendicular to x goes wrong for ours: one square in the plane x = const (two
// triangles, corners on lattice points), and every lattice row through it; counts the rows whose
// crossing is not exactly the plane's x (the parity test then puts the points on the plane on
// the side the rounding picks).
int x_face_check() {
  Grid g;
  g.dx = kR / 20, g.origin = {-1.1, -1.1, -1.1};
  size_t off = 0, rows = 0;
  std::vector<double> xs;
  for (int64_t i = 0; i < 44; ++i) {
    TriangleMesh m;
    m.vertices = {g.point(i, 2, 2), g.point(i, 40, 2), g.point(i, 40, 40), g.point(i, 2, 40)};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    const gridsph::geometry::RowCrossings rc(m);
    for (int64_t j = 3; j < 40; ++j)
      for (int64_t k = 3; k < 40; ++k) {
        const P3 p = g.point(i, j, k);
        rc.crossings(p[1], p[2], xs);
        ++rows;
        off += xs.size() != 1 || xs[0] != p[0];
      }
  }
  std::printf("x-face check: %zu of %zu rows through a face in a lattice plane x = const get a crossing x other than "
              "the plane's\n", off, rows);
  return 0;
}

int bench(const std::string& method, const std::string& mesh_name, bool fine, const std::string& ref_dir) {
  if (mesh_name == "box8") return bench_box8(method, fine);
  const Case c = make_case(mesh_name, fine);
  const Grid& g = c.grid;
  const double thickness = 3 * g.dx;
  const double rss0 = maxrss_mb();
  Result r = run(method, c.mesh, g, thickness);
  const double rss = maxrss_mb() - rss0;  // the first run's: later ones reuse the freed memory
  // The machine is shared: the fastest of SDF_REPS runs (default 3) stands for each time.
  const int reps = std::getenv("SDF_REPS") ? std::max(1, std::atoi(std::getenv("SDF_REPS"))) : 3;
  for (int i = 1; i < reps; ++i) {
    const Result again = run(method, c.mesh, g, thickness);
    r.build_time = fastest(r.build_time, again.build_time);
    r.inside_time = fastest(r.inside_time, again.inside_time);
    r.layer_time = fastest(r.layer_time, again.layer_time);
  }

  // Inside: counts, volume, points on the wrong side of the analytic shape.
  size_t inside = 0, wrong = 0, wrong_beyond = 0, face_points = 0, face_inside = 0;
  const double tol = mesh_tolerance(c);
  for (int64_t k = 0; k < g.n[2]; ++k)
    for (int64_t j = 0; j < g.n[1]; ++j)
      for (int64_t i = 0; i < g.n[0]; ++i) {
        const bool in = r.inside[g.index(i, j, k)];
        inside += in;
        if (c.shape.kind == Shape::Box) {
          const int s = c.shape.box_side(i, j, k);
          if (s == 0) ++face_points, face_inside += in;
          else if ((s > 0) != in) ++wrong, ++wrong_beyond;
        } else {
          const double s = c.shape.sdf(g.point(i, j, k));
          if ((s < 0) != in) {
            ++wrong;
            if (std::abs(s) > tol) ++wrong_beyond;
          }
        }
      }
  const double volume = c.shape.volume(g);
  const double volume_err = 100 * (double(inside) * g.dx * g.dx * g.dx - volume) / volume;

  // Wall: direction and length of each wall vector against the analytic outward normal.
  std::string wall_pts = std::to_string(r.wall_index.size()), normal_err = "-", dist_err = "-";
  if (c.shape.kind != Shape::Box) {
    size_t analytic = 0;
    for (int64_t k = 0; k < g.n[2]; ++k)
      for (int64_t j = 0; j < g.n[1]; ++j)
        for (int64_t i = 0; i < g.n[0]; ++i) {
          const double s = c.shape.sdf(g.point(i, j, k));
          analytic += s < 0 && -s <= thickness;
        }
    double sum = 0, worst = 0, dworst = 0;
    for (size_t w = 0; w < r.wall_index.size(); ++w) {
      const size_t n = r.wall_index[w];
      const int64_t i = int64_t(n % size_t(g.n[0])), j = int64_t((n / size_t(g.n[0])) % size_t(g.n[1])),
                    k = int64_t(n / (size_t(g.n[0]) * size_t(g.n[1])));
      P3 na;
      const double s = c.shape.sdf(g.point(i, j, k), &na);
      const P3& v = r.wall_vec[w];
      const double len = norm(v);
      const double a = len > 0 ? std::acos(std::clamp(dot(v, na) / len, -1.0, 1.0)) * 180 / kPi : 180;
      sum += a, worst = std::max(worst, a);
      dworst = std::max(dworst, std::abs(len - (-s)) / g.dx);
    }
    wall_pts += " (" + std::to_string(analytic) + ")";
    if (!r.wall_index.empty())
      normal_err = fmt("%.3f", sum / double(r.wall_index.size())) + " / " + fmt("%.2f", worst), dist_err = fmt("%.3f", dworst);
  }

  // Robustness: the open spheres against the closed sphere, same method, same lattice.
  std::string changed = "-";
  const std::string ref = ref_dir + "/sdf_ref_" + method + (fine ? "_fine" : "_coarse") + ".bin";
  if (mesh_name == "sphere") {
    std::ofstream(ref, std::ios::binary).write(reinterpret_cast<const char*>(r.inside.data()), std::streamsize(r.inside.size()));
  } else if (mesh_name.rfind("sphere_", 0) == 0) {
    std::vector<uint8_t> closed(g.size(), 2);
    std::ifstream f(ref, std::ios::binary);
    if (f.read(reinterpret_cast<char*>(closed.data()), std::streamsize(closed.size()))) {
      size_t n = 0;
      for (size_t i = 0; i < g.size(); ++i) n += closed[i] != r.inside[i];
      changed = std::to_string(n);
    } else {
      changed = "(run sphere first)";
    }
  }

  std::string notes = r.notes;
  if (c.shape.kind == Shape::Box)
    notes += std::to_string(face_inside) + " of " + std::to_string(face_points) + " points on faces inside; ";
  else
    notes += "mesh tol " + fmt("%.2g", tol / g.dx) + " dx; ";
  std::string mem = fmt("%.1f", rss);
  if (r.own_bytes >= 0) mem += " (" + fmt("%.1f", r.own_bytes / 1048576.0) + ")";
  notes += "load " + load_average();
  std::printf("| %s (%zu tri) | %s | %.5g | %zu | %d | %s | %s | %s | %s | %zu | %+.3f | %zu / %zu | %s | %s | %s | %s | %s | %s |\n",
              mesh_name.c_str(), c.mesh.size(), method.c_str(), g.dx, g.size(), omp_get_max_threads(),
              seconds(r.build_time).c_str(), seconds(r.inside_time).c_str(), seconds(r.layer_time).c_str(), mem.c_str(), inside, volume_err, wrong_beyond, wrong, wall_pts.c_str(), normal_err.c_str(),
              dist_err.c_str(), changed.c_str(), r.open_report.c_str(), notes.c_str());
  return 0;
}

}  // namespace
}  // namespace sdfbench

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--header") == 0) {
    sdfbench::header();
    return 0;
  }
  if (argc == 2 && std::strcmp(argv[1], "--x-face-check") == 0) return sdfbench::x_face_check();
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s --header | --x-face-check | ours|cgal|openvdb sphere|sphere_hole|sphere_pinhole|sphere_crack|torus|box|box8 coarse|fine [ref_dir]\n", argv[0]);
    return 2;
  }
  try {
    return sdfbench::bench(argv[1], argv[2], std::strcmp(argv[3], "fine") == 0, argc > 4 ? argv[4] : "/tmp");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sdf_compare: %s\n", e.what());
    return 1;
  }
}
