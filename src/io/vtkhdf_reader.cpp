#include "io/vtkhdf_reader.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <numeric>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#ifdef GRIDSPH_HAVE_HDF5
#include <hdf5.h>
#endif

namespace gridsph {

#ifdef GRIDSPH_HAVE_HDF5

namespace {

struct Closer {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Closer() {
    if (id >= 0) close(id);
  }
};

// The rows of dataset `name` under `group` read as mtype (comps values each), or false when it
// is absent.
template <class T>
bool read_rows(hid_t group, const char* name, hid_t mtype, size_t rows, int comps, std::vector<T>& out,
               const std::string& path) {
  if (H5Lexists(group, name, H5P_DEFAULT) <= 0) return false;
  const Closer ds{H5Dopen2(group, name, H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) throw std::runtime_error(fmt::format("{}: cannot open {}", path, name));
  const Closer space{H5Dget_space(ds.id), H5Sclose};
  if (H5Sget_simple_extent_npoints(space.id) != hssize_t(rows * size_t(comps)))
    throw std::runtime_error(fmt::format("{}: {} does not hold {} x {} values", path, name, rows, comps));
  out.resize(rows * size_t(comps));
  if (rows > 0 && H5Dread(ds.id, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw std::runtime_error(fmt::format("{}: cannot read {}", path, name));
  return true;
}

}  // namespace

Snapshot read_vtkhdf(const std::string& path, int dim) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such file");
  const Closer file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (file.id < 0) throw std::runtime_error(path + ": not an HDF5 file");
  if (H5Lexists(file.id, "VTKHDF", H5P_DEFAULT) <= 0) throw std::runtime_error(path + ": no /VTKHDF group");
  const Closer root{H5Gopen2(file.id, "VTKHDF", H5P_DEFAULT), H5Gclose};
  // The pieces' point counts; every point is one vertex cell.
  const Closer counts{H5Dopen2(root.id, "NumberOfPoints", H5P_DEFAULT), H5Dclose};
  if (counts.id < 0) throw std::runtime_error(path + ": no NumberOfPoints (not a VTKHDF UnstructuredGrid)");
  const Closer cs{H5Dget_space(counts.id), H5Sclose};
  std::vector<int64_t> per_piece(size_t(H5Sget_simple_extent_npoints(cs.id)));
  if (H5Dread(counts.id, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, per_piece.data()) < 0)
    throw std::runtime_error(path + ": cannot read NumberOfPoints");
  const size_t n = size_t(std::accumulate(per_piece.begin(), per_piece.end(), int64_t(0)));
  Snapshot s;
  s.dim = dim;
  if (!read_rows(root.id, "Points", H5T_NATIVE_DOUBLE, n, 3, s.pos, path))
    throw std::runtime_error(path + ": no Points");
  s.vel.assign(3 * n, 0.0);
  s.rho.assign(n, 0.0);
  s.p.assign(n, 0.0);
  s.type.assign(n, 0);
  s.id.resize(n);
  std::iota(s.id.begin(), s.id.end(), 0u);
  if (H5Lexists(root.id, "PointData", H5P_DEFAULT) > 0) {
    const Closer pd{H5Gopen2(root.id, "PointData", H5P_DEFAULT), H5Gclose};
    read_rows(pd.id, "velocity", H5T_NATIVE_DOUBLE, n, 3, s.vel, path);
    read_rows(pd.id, "density", H5T_NATIVE_DOUBLE, n, 1, s.rho, path);
    read_rows(pd.id, "pressure", H5T_NATIVE_DOUBLE, n, 1, s.p, path);
    read_rows(pd.id, "type", H5T_NATIVE_UINT8, n, 1, s.type, path);
    read_rows(pd.id, "id", H5T_NATIVE_UINT32, n, 1, s.id, path);
  }
  // Fluid first, then boundary, each by id, as one process's snapshot holds them (whatever the
  // pieces).
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return s.type[a] != s.type[b] ? s.type[a] < s.type[b] : s.id[a] < s.id[b];
  });
  Snapshot o = s;
  for (size_t k = 0; k < n; ++k) {
    const size_t from = order[k];
    for (int d = 0; d < 3; ++d) o.pos[3 * k + d] = s.pos[3 * from + d], o.vel[3 * k + d] = s.vel[3 * from + d];
    o.rho[k] = s.rho[from], o.p[k] = s.p[from], o.type[k] = s.type[from], o.id[k] = s.id[from];
  }
  o.n_fluid = size_t(std::count(s.type.begin(), s.type.end(), uint8_t(0)));
  o.n_boundary = n - o.n_fluid;
  return o;
}

#else  // built without HDF5

Snapshot read_vtkhdf(const std::string& path, int) {
  throw std::runtime_error(path + ": this build has no HDF5 (install libhdf5-openmpi-dev and rebuild)");
}

#endif

}  // namespace gridsph
