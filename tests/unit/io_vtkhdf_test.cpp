// write_vtkhdf (io/vtkhdf_writer.hpp) read back with HDF5 itself, at sizes that cut every
// dataset into several of the writer's 4 MiB blocks (and, deflated, into several chunks), with a
// last block cut short: every value of every dataset equals the snapshot's, in every position
// mode. The short runs' frames are read back by VTK's vtkHDFReader in tests/cli/test_hdf5_frames.py.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <hdf5.h>

#include "io/vtkhdf_reader.hpp"
#include "io/vtkhdf_writer.hpp"
#include "model/case_config.hpp"

namespace fs = std::filesystem;
using gridsph::Snapshot;

namespace {

// n particles with values that differ in every row and bit (a lattice of cells, offsets in
// them, velocities of both signs), ids a permutation.
Snapshot particles(size_t n) {
  Snapshot s;
  s.dim = 3;
  s.n_fluid = n - n / 7;
  s.n_boundary = n / 7;
  s.grid_origin[0] = 1000.25, s.grid_origin[1] = -3.5, s.grid_origin[2] = 0.125;
  s.cell_size = 0.0046;
  for (size_t k = 0; k < n; ++k) {
    const int32_t c[3] = {int32_t(k % 97), int32_t((k / 97) % 89), int32_t(k / 8633)};
    for (int a = 0; a < 3; ++a) {
      const float off = float(s.cell_size) * float((k * 7 + size_t(a) * 13) % 1000) / 1000.0f;
      s.cell.push_back(c[a]);
      s.offset.push_back(off);
      s.pos.push_back(s.grid_origin[a] + double(c[a]) * s.cell_size + double(off));
      s.vel.push_back((double(k % 1009) - 504.5) * 1e-3 * (a + 1));
    }
    s.rho.push_back(1000.0 + double(k % 4099) * 1e-4);
    s.p.push_back(double(k) * 0.37);
    s.id.push_back(uint32_t((k * 48271) % n));  // n below is prime to 48271
    s.type.push_back(k < s.n_fluid ? 0 : 1);
  }
  return s;
}

template <class T>
std::vector<T> dataset(hid_t file, const std::string& name, hid_t mtype) {
  const hid_t ds = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  EXPECT_GE(ds, 0) << name;
  if (ds < 0) return {};
  const hid_t space = H5Dget_space(ds);
  const hssize_t count = H5Sget_simple_extent_npoints(space);
  std::vector<T> v(static_cast<size_t>(count));
  EXPECT_GE(H5Dread(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0) << name;
  H5Sclose(space);
  H5Dclose(ds);
  return v;
}

struct Case {
  size_t n;
  std::string position;
  int compression;
};

class VtkHdfWriterBlocks : public ::testing::TestWithParam<Case> {};

TEST_P(VtkHdfWriterBlocks, EveryDatasetHoldsTheSnapshotExactly) {
  if (!gridsph::hdf5_frames_available()) {
    GTEST_SKIP() << "this build has no HDF5";
  }
  const Case c = GetParam();
  const Snapshot s = particles(c.n);
  const size_t n = s.size();
  const fs::path dir = fs::temp_directory_path() / ("gridsph_vtkhdf_" + c.position + std::to_string(c.compression));
  fs::create_directories(dir);
  const std::string path = (dir / "frame.hdf").string();
  gridsph::write_vtkhdf(path, s, {gridsph::output_field_names(), c.position, c.compression}, nullptr);
  ASSERT_FALSE(fs::exists(path + ".tmp"));

  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const auto offsets = dataset<int64_t>(file, "/VTKHDF/Offsets", H5T_NATIVE_INT64);
  const auto conn = dataset<int64_t>(file, "/VTKHDF/Connectivity", H5T_NATIVE_INT64);
  const auto types = dataset<uint8_t>(file, "/VTKHDF/Types", H5T_NATIVE_UINT8);
  ASSERT_EQ(offsets.size(), n + 1);
  ASSERT_EQ(conn.size(), n);
  ASSERT_EQ(types.size(), n);
  for (size_t k = 0; k <= n; ++k) ASSERT_EQ(offsets[k], int64_t(k)) << k;
  for (size_t k = 0; k < n; ++k) ASSERT_EQ(conn[k], int64_t(k)) << k;
  for (size_t k = 0; k < n; ++k) ASSERT_EQ(types[k], 1) << k;  // VTK_VERTEX
  const auto speed = dataset<double>(file, "/VTKHDF/PointData/speed", H5T_NATIVE_DOUBLE);
  ASSERT_EQ(speed.size(), n);
  for (size_t k = 0; k < n; ++k) ASSERT_EQ(speed[k], s.speed(k)) << k;
  if (c.position == "float") {
    const auto pf = dataset<float>(file, "/VTKHDF/Points", H5T_NATIVE_FLOAT);
    ASSERT_EQ(pf.size(), 3 * n);
    for (size_t i = 0; i < 3 * n; ++i) ASSERT_EQ(pf[i], float(s.pos[i])) << i;
  }
  if (c.position == "exact") {
    EXPECT_EQ(dataset<int32_t>(file, "/VTKHDF/PointData/cell", H5T_NATIVE_INT32), s.cell);
    EXPECT_EQ(dataset<float>(file, "/VTKHDF/PointData/offset", H5T_NATIVE_FLOAT), s.offset);
  }
  H5Fclose(file);

  // The reader (the view's replay, `gridsph convert`) orders fluid first, each type by id.
  const Snapshot r = gridsph::read_vtkhdf(path, 3);
  ASSERT_EQ(r.size(), n);
  ASSERT_EQ(r.n_fluid, s.n_fluid);
  std::vector<size_t> where(n);
  for (size_t k = 0; k < n; ++k) where[s.id[k]] = k;
  for (size_t k = 0; k < n; ++k) {
    const size_t from = where[r.id[k]];
    for (int a = 0; a < 3; ++a) {
      const double x = s.pos[3 * from + a];
      ASSERT_EQ(r.pos[3 * k + a], c.position == "float" ? double(float(x)) : x) << k;
      ASSERT_EQ(r.vel[3 * k + a], s.vel[3 * from + a]) << k;
    }
    ASSERT_EQ(r.rho[k], s.rho[from]) << k;
    ASSERT_EQ(r.p[k], s.p[from]) << k;
    ASSERT_EQ(r.type[k], s.type[from]) << k;
  }
  fs::remove_all(dir);
}

// 600,011 rows: Points and velocity are 14.4 MB (4 blocks), the Int64 vertex arrays 4.8 MB (2
// blocks), the last block of each short. Deflated: 70,001 rows, two chunks of 65,536.
INSTANTIATE_TEST_SUITE_P(Positions, VtkHdfWriterBlocks,
                         ::testing::Values(Case{600011, "double", 0}, Case{600011, "float", 0},
                                           Case{600011, "exact", 0}, Case{70001, "double", 1}),
                         [](const auto& info) {
                           return info.param.position + "_deflate" + std::to_string(info.param.compression);
                         });

}  // namespace
