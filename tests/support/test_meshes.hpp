#pragma once
// Meshes made in the tests themselves (never downloaded): an icosphere, a torus and a box, and
// writers for the formats gridsph reads (binary and ASCII STL, OBJ, ASCII PLY).
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <unistd.h>

#include "geometry/triangle_mesh.hpp"

namespace gridsph::testing {

using geometry::P3;
using geometry::TriangleMesh;

// The icosahedron subdivided `levels` times, its vertices on the sphere of radius r about c;
// outward (counter-clockwise seen from outside) triangles.
inline TriangleMesh icosphere(double r, int levels, const P3& c = {0, 0, 0}) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<P3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                       {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<uint32_t, 3>> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11},
                                            {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                            {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9},
                                            {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  auto unit = [](P3 p) {
    const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return P3{p[0] / n, p[1] / n, p[2] / n};
  };
  for (P3& p : v) p = unit(p);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto middle = [&](uint32_t a, uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(unit({(v[a][0] + v[b][0]) / 2, (v[a][1] + v[b][1]) / 2, (v[a][2] + v[b][2]) / 2}));
      return mid[key] = uint32_t(v.size() - 1);
    };
    std::vector<std::array<uint32_t, 3>> g;
    for (auto& tri : f) {
      const uint32_t a = middle(tri[0], tri[1]), b = middle(tri[1], tri[2]), cc = middle(tri[2], tri[0]);
      g.push_back({tri[0], a, cc});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], cc, b});
      g.push_back({a, b, cc});
    }
    f = g;
  }
  TriangleMesh m;
  for (const P3& p : v) m.vertices.push_back({c[0] + r * p[0], c[1] + r * p[1], c[2] + r * p[2]});
  m.triangles = f;
  return m;
}

// A torus about the z axis: major radius R, minor r, n x m quads split in two.
inline TriangleMesh torus(double R, double r, int n, int m) {
  TriangleMesh t;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * std::numbers::pi * i / n, w = 2 * std::numbers::pi * j / m;
      t.vertices.push_back({(R + r * std::cos(w)) * std::cos(u), (R + r * std::cos(w)) * std::sin(u), r * std::sin(w)});
    }
  auto id = [&](int i, int j) { return uint32_t(((i + n) % n) * m + (j + m) % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      t.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

// The box [lo, hi], two triangles a face, outward.
inline TriangleMesh box_mesh(const P3& lo, const P3& hi) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k) m.vertices.push_back({k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]});
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

// A tank open at the top as one closed solid: the box [-t, L+t] x [-t, W+t] x [-floor, H] less
// the cavity [0, L] x [0, W] x [0, H] (scripts/make_meshes.py's tank, which the shipped
// cases/meshes/tank.stl is). Its seams run along the cavity's edges and corners.
inline TriangleMesh open_tank(double L, double W, double H, double t, double floor) {
  TriangleMesh m;
  const double o[4][2] = {{-t, -t}, {L + t, -t}, {L + t, W + t}, {-t, W + t}};  // counter-clockwise from +z
  const double in[4][2] = {{0, 0}, {L, 0}, {L, W}, {0, W}};
  for (const auto& q : o) m.vertices.push_back({q[0], q[1], -floor});
  for (const auto& q : o) m.vertices.push_back({q[0], q[1], H});
  for (const auto& q : in) m.vertices.push_back({q[0], q[1], 0});
  for (const auto& q : in) m.vertices.push_back({q[0], q[1], H});
  const uint32_t ob = 0, ot = 4, ib = 8, it = 12;
  auto quad = [&](uint32_t a, uint32_t b, uint32_t c, uint32_t d) {  // counter-clockwise seen from outside
    m.triangles.push_back({a, b, c});
    m.triangles.push_back({a, c, d});
  };
  quad(ob + 0, ob + 3, ob + 2, ob + 1);  // outer bottom
  quad(ib + 0, ib + 1, ib + 2, ib + 3);  // cavity floor
  for (uint32_t k = 0; k < 4; ++k) {
    const uint32_t n = (k + 1) % 4;
    quad(ob + k, ob + n, ot + n, ot + k);  // outer side
    quad(ib + n, ib + k, it + k, it + n);  // cavity side
    quad(ot + k, ot + n, it + n, it + k);  // rim
  }
  return m;
}

inline void write_stl_binary(const std::string& path, const TriangleMesh& m) {
  std::ofstream o(path, std::ios::binary);
  char header[80] = "gridsph test mesh (binary STL)";
  o.write(header, 80);
  const uint32_t n = uint32_t(m.size());
  o.write(reinterpret_cast<const char*>(&n), 4);
  for (size_t t = 0; t < m.size(); ++t) {
    float f[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) f[3 + 3 * k + d] = float(m.corner(t, k)[d]);
    o.write(reinterpret_cast<const char*>(f), sizeof f);
    const uint16_t attr = 0;
    o.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

inline void write_stl_ascii(const std::string& path, const TriangleMesh& m) {
  std::ofstream o(path);
  o.precision(17);
  o << "solid test\n";
  for (size_t t = 0; t < m.size(); ++t) {
    o << " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) o << "   vertex " << m.corner(t, k)[0] << ' ' << m.corner(t, k)[1] << ' ' << m.corner(t, k)[2] << '\n';
    o << "  endloop\n endfacet\n";
  }
  o << "endsolid test\n";
}

inline void write_obj(const std::string& path, const TriangleMesh& m) {
  std::ofstream o(path);
  o.precision(17);
  for (const P3& p : m.vertices) o << "v " << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  for (const auto& t : m.triangles) o << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
}

inline void write_ply(const std::string& path, const TriangleMesh& m) {
  std::ofstream o(path);
  o.precision(17);
  o << "ply\nformat ascii 1.0\nelement vertex " << m.vertices.size()
    << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << m.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const P3& p : m.vertices) o << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  for (const auto& t : m.triangles) o << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
}

// A fresh folder under the system's temporary one, for a test's files.
inline std::filesystem::path temp_folder(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("gridsph_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace gridsph::testing
