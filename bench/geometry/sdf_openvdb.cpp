// OpenVDB's answer to issue 29: meshToLevelSet, a narrow-band signed distance on a sparse voxel
// grid, its voxel centres placed exactly on the lattice points (so a lattice point's value is a
// voxel's, with no interpolation), inside = the sign, the wall vector = the gradient's direction
// times |value|.
//
// Band: 5 voxels each side, so that the wall layer (3 dx) and the gradient's central differences
// at its edge stay in the band; outside the band the grid holds +-background tiles, whose sign
// is still the inside test. Threads: OpenVDB runs on TBB (limited with tbb::global_control to
// the OpenMP thread count); the sampling loops are OpenMP with one ValueAccessor per thread
// (accessors cache nodes and are not thread safe; the grid itself is read-only).
#include <openvdb/openvdb.h>
#include <openvdb/tools/GridOperators.h>
#include <openvdb/tools/MeshToVolume.h>
#include <omp.h>
#include <tbb/global_control.h>

#include <cmath>

#include "sdf_common.hpp"

namespace sdfbench {

Result run_openvdb(const TriangleMesh& m, const Grid& g, double thickness) {
  openvdb::initialize();
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, size_t(omp_get_max_threads()));
  Result r;
  r.inside.assign(g.size(), 0);
  const float half_width = 5.0f;

  Stopwatch clock;
  // OpenVDB takes float vertices: a mesh far from the origin, or a face meant to lie on a lattice
  // plane, is rounded to float before anything else.
  std::vector<openvdb::Vec3s> pts;
  pts.reserve(m.vertices.size());
  for (const P3& p : m.vertices) pts.emplace_back(float(p[0]), float(p[1]), float(p[2]));
  std::vector<openvdb::Vec3I> tris;
  tris.reserve(m.triangles.size());
  for (const auto& t : m.triangles) tris.emplace_back(t[0], t[1], t[2]);
  auto xform = openvdb::math::Transform::createLinearTransform(g.dx);
  xform->postTranslate(openvdb::Vec3d(g.origin[0] + 0.5 * g.dx, g.origin[1] + 0.5 * g.dx, g.origin[2] + 0.5 * g.dx));
  openvdb::FloatGrid::Ptr sdf = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xform, pts, tris, half_width);
  r.build_time = clock.lap();
  r.own_bytes = double(sdf->memUsage());
  r.open_report = "not reported";

  size_t zeros = 0;
  clock.lap();
#pragma omp parallel reduction(+ : zeros)
  {
    auto acc = sdf->getConstAccessor();
#pragma omp for schedule(dynamic)
    for (int64_t k = 0; k < g.n[2]; ++k)
      for (int64_t j = 0; j < g.n[1]; ++j)
        for (int64_t i = 0; i < g.n[0]; ++i) {
          const float v = acc.getValue(openvdb::Coord(int(i), int(j), int(k)));
          if (v == 0) ++zeros;
          r.inside[g.index(i, j, k)] = v < 0;
        }
  }
  r.inside_time = clock.lap();
  if (zeros) r.notes += std::to_string(zeros) + " values exactly 0 (counted outside); ";

  clock.lap();
  openvdb::Vec3SGrid::Ptr grad = openvdb::tools::gradient(*sdf);
  r.own_bytes += double(grad->memUsage());
  std::vector<std::vector<size_t>> idx(size_t(g.n[2]));
  std::vector<std::vector<P3>> vec(size_t(g.n[2]));
#pragma omp parallel
  {
    auto acc = sdf->getConstAccessor();
    auto gacc = grad->getConstAccessor();
#pragma omp for schedule(dynamic)
    for (int64_t k = 0; k < g.n[2]; ++k)
      for (int64_t j = 0; j < g.n[1]; ++j)
        for (int64_t i = 0; i < g.n[0]; ++i) {
          const openvdb::Coord c{int(i), int(j), int(k)};
          const float v = acc.getValue(c);
          if (!(v < 0) || -v > thickness) continue;
          openvdb::Vec3s n = gacc.getValue(c);
          const double len = n.length();
          if (!(len > 0)) continue;  // no direction: not a wall point the method can give
          const double s = -double(v) / len;
          idx[size_t(k)].push_back(g.index(i, j, k));
          vec[size_t(k)].push_back({n[0] * s, n[1] * s, n[2] * s});
        }
  }
  for (size_t k = 0; k < idx.size(); ++k) {
    r.wall_index.insert(r.wall_index.end(), idx[k].begin(), idx[k].end());
    r.wall_vec.insert(r.wall_vec.end(), vec[k].begin(), vec[k].end());
  }
  r.layer_time = clock.lap();
  return r;
}

}  // namespace sdfbench
