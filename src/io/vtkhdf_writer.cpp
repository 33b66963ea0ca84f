#include "io/vtkhdf_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"

#ifdef GRIDSPH_HAVE_HDF5
#include <hdf5.h>
#endif

namespace gridsph {

#ifdef GRIDSPH_HAVE_HDF5

namespace {

// Fails with the file's name and what HDF5 refused.
void need(bool ok, const std::string& path, const char* what) {
  if (!ok) throw std::runtime_error(fmt::format("{}: HDF5 could not {}", path, what));
}

// An HDF5 handle closed at scope exit.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  operator hid_t() const { return id_; }
  bool ok() const { return id_ >= 0; }
  void reset(hid_t id) {
    close();
    id_ = id;
  }
  herr_t close() {
    const herr_t e = id_ >= 0 ? close_(id_) : 0;
    id_ = -1;
    return e;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// Where this process's rows go: its piece index, its first row in the per-point datasets and the
// total over the processes; the same for the per-piece datasets (one row per piece) and the
// offsets (n + 1 rows per piece).
struct Rows {
  int piece = 0, pieces = 1;
  hsize_t first = 0, total = 0;
};

class FrameFile {
 public:
  FrameFile(const std::string& path, const std::string& tmp, const Rows& rows, int compression, const void* comm)
      : path_(path), rows_(rows), compression_(compression), fapl_(H5Pcreate(H5P_FILE_ACCESS), H5Pclose),
        dxpl_(H5Pcreate(H5P_DATASET_XFER), H5Pclose),
        file_(-1, H5Fclose), root_(-1, H5Gclose) {
#ifdef H5_HAVE_PARALLEL
    if (comm) {
      need(H5Pset_fapl_mpio(fapl_, *static_cast<const MPI_Comm*>(comm), MPI_INFO_NULL) >= 0, path_, "use MPI-IO");
      // Each process writes its own rows. Independent writes measured 2.5x faster than collective
      // ones here (3 processes on 2 cores, 9 MB frames: 0.25 s against 0.64 s a frame); deflated
      // datasets need collective writes in parallel HDF5.
      const H5FD_mpio_xfer_t mode = compression > 0 ? H5FD_MPIO_COLLECTIVE : H5FD_MPIO_INDEPENDENT;
      need(H5Pset_dxpl_mpio(dxpl_, mode) >= 0, path_, "set the MPI-IO transfer mode");
    }
#else
    if (comm) throw std::runtime_error(path_ + ": this HDF5 is not built for MPI (install libhdf5-openmpi-dev)");
#endif
    file_.reset(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl_));
    need(file_.ok(), path_, "create the file");
    root_.reset(H5Gcreate2(file_, "VTKHDF", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    need(root_.ok(), path_, "create /VTKHDF");
  }

  hid_t root() const { return root_; }

  void attribute_ints(const char* name, const std::vector<int64_t>& v) {
    const hsize_t n = v.size();
    Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
    Handle a(H5Acreate2(root_, name, H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    need(a.ok() && H5Awrite(a, H5T_NATIVE_INT64, v.data()) >= 0, path_, name);
  }
  void attribute_doubles(const char* name, const std::vector<double>& v) {
    const hsize_t n = v.size();
    Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
    Handle a(H5Acreate2(root_, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    need(a.ok() && H5Awrite(a, H5T_NATIVE_DOUBLE, v.data()) >= 0, path_, name);
  }
  void attribute_string(const char* name, const std::string& v) {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, v.size());
    H5Tset_strpad(type, H5T_STR_NULLPAD);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle a(H5Acreate2(root_, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    need(a.ok() && H5Awrite(a, type, v.data()) >= 0, path_, name);
  }

  // A dataset of `total` rows of `comps` values (file type ftype), this process writing `n` rows
  // from `data` (memory type mtype, rows in order) at row `first`. Every process calls it
  // (collective).
  void dataset(hid_t group, const char* name, hid_t ftype, hid_t mtype, int comps, hsize_t first, hsize_t n,
               hsize_t total, const void* data) {
    Handle ds = create(group, name, ftype, comps, total);
    const size_t row_bytes = size_t(comps) * H5Tget_size(mtype);
    const hsize_t block = block_rows(row_bytes, n);
    for (hsize_t k = 0; k < n || k == 0; k += block)
      write_rows(ds, name, mtype, comps, first + k, std::min(block, n - k),
                 static_cast<const char*>(data) + k * row_bytes);
  }

  // The same for an array the writer makes (the vertex cells, float points, speed): fill(k0, k1,
  // out) writes rows k0 .. k1 - 1 into out, block by block, so that no whole copy is held.
  template <class T, class Fill>
  void computed(hid_t group, const char* name, hid_t ftype, hid_t mtype, int comps, hsize_t first, hsize_t n,
                hsize_t total, Fill fill) {
    Handle ds = create(group, name, ftype, comps, total);
    const hsize_t block = block_rows(size_t(comps) * sizeof(T), n);
    std::vector<T> buf(size_t(std::min(block, n)) * size_t(comps));
    for (hsize_t k = 0; k < n || k == 0; k += block) {
      const hsize_t m = std::min(block, n - k);
      fill(size_t(k), size_t(k + m), buf.data());
      write_rows(ds, name, mtype, comps, first + k, m, buf.data());
    }
  }

  // Per-point rows of this process.
  void points(hid_t group, const char* name, hid_t ftype, hid_t mtype, int comps, const void* data, hsize_t n) {
    dataset(group, name, ftype, mtype, comps, rows_.first, n, rows_.total, data);
  }
  template <class T, class Fill>
  void computed_points(hid_t group, const char* name, hid_t ftype, hid_t mtype, int comps, hsize_t n, Fill fill) {
    computed<T>(group, name, ftype, mtype, comps, rows_.first, n, rows_.total, fill);
  }

  void close() {
    root_.close();
    need(file_.close() >= 0, path_, "close the file");
  }

 private:
  // Uncompressed, a process writes its rows in blocks of about 4 MiB (one H5Dwrite, so one pwrite,
  // each): one 240 MB pwrite into the page cache measured 1.5-3x slower here than the same bytes
  // in 4 MiB pieces, and the arrays the writer makes need only a block's buffer. Deflated
  // datasets go in one write: under MPI they are written collectively, which needs the same
  // calls on every process, and a block would cut chunks.
  static constexpr size_t kBlockBytes = size_t(4) << 20;
  hsize_t block_rows(size_t row_bytes, hsize_t n) const {
    if (compression_ > 0) return std::max<hsize_t>(n, 1);
    return std::max<hsize_t>(1, hsize_t(kBlockBytes / row_bytes));
  }

  Handle create(hid_t group, const char* name, hid_t ftype, int comps, hsize_t total) {
    const int rank = comps > 1 ? 2 : 1;
    const hsize_t dims[2] = {total, hsize_t(comps)};
    Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    // Every row is written, so HDF5 need not write fill values first.
    need(H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER) >= 0, path_, "set the fill time");
    if (compression_ > 0 && total > 0) {
      const hsize_t chunk[2] = {std::min<hsize_t>(total, 65536), hsize_t(comps)};
      need(H5Pset_chunk(dcpl, rank, chunk) >= 0 && H5Pset_deflate(dcpl, unsigned(compression_)) >= 0, path_,
           "set up compression");
    }
    Handle ds(H5Dcreate2(group, name, ftype, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose);
    need(ds.ok(), path_, name);
    return ds;
  }

  // Rows first .. first + n - 1 from data; n = 0 takes part in a collective write with nothing.
  void write_rows(hid_t ds, const char* name, hid_t mtype, int comps, hsize_t first, hsize_t n, const void* data) {
    const int rank = comps > 1 ? 2 : 1;
    Handle fs(H5Dget_space(ds), H5Sclose);
    const hsize_t start[2] = {first, 0}, count[2] = {n, hsize_t(comps)};
    Handle ms(H5Screate_simple(rank, count, nullptr), H5Sclose);
    if (n > 0) {
      need(H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr) >= 0, path_, name);
    } else {
      H5Sselect_none(fs);
      H5Sselect_none(ms);
    }
    need(H5Dwrite(ds, mtype, ms, fs, dxpl_, data) >= 0, path_, name);
  }

  std::string path_;
  Rows rows_;
  int compression_;
  Handle fapl_, dxpl_, file_, root_;
};

// This process's rows among all processes' (an exclusive scan of the counts over comm).
Rows rows_of(hsize_t n, const void* comm) {
  Rows r;
  r.total = n;
#ifdef H5_HAVE_PARALLEL
  if (comm) {
    const MPI_Comm c = *static_cast<const MPI_Comm*>(comm);
    MPI_Comm_rank(c, &r.piece);
    MPI_Comm_size(c, &r.pieces);
    unsigned long long mine = n, before = 0, total = 0;
    MPI_Exscan(&mine, &before, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, c);
    if (r.piece == 0) before = 0;  // MPI leaves rank 0's result undefined
    MPI_Allreduce(&mine, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, c);
    r.first = before;
    r.total = total;
  }
#else
  (void)comm;
#endif
  return r;
}

}  // namespace

bool hdf5_frames_available() { return true; }
bool hdf5_frames_parallel() {
#ifdef H5_HAVE_PARALLEL
  return true;
#else
  return false;
#endif
}

void write_vtkhdf(const std::string& path, const Snapshot& s, const VtkHdfOptions& o, const void* comm) {
  const size_t n = s.size();
  if (s.pos.size() < 3 * n || s.vel.size() < 3 * n || s.rho.size() < n || s.p.size() < n || s.id.size() < n ||
      s.type.size() < n)
    throw std::runtime_error(path + ": snapshot arrays shorter than its particle count");
  const Rows rows = rows_of(n, comm);
  const std::string tmp = path + ".tmp";
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  FrameFile f(path, tmp, rows, o.compression, comm);
  f.attribute_ints("Version", {1, 0});
  f.attribute_string("Type", "UnstructuredGrid");
  const bool exact_cells = o.position == "exact" && !s.cell.empty();
  if (exact_cells) {
    f.attribute_doubles("GridOrigin", {s.grid_origin[0], s.grid_origin[1], s.grid_origin[2]});
    f.attribute_doubles("CellSize", {s.cell_size});
  }
  // Per piece: the counts, one row per process.
  const hsize_t pieces = hsize_t(rows.pieces), piece = hsize_t(rows.piece);
  const int64_t count = int64_t(n);
  for (const char* name : {"NumberOfPoints", "NumberOfCells", "NumberOfConnectivityIds"})
    f.dataset(f.root(), name, H5T_STD_I64LE, H5T_NATIVE_INT64, 1, piece, 1, pieces, &count);
  // The vertex cells: piece-local ids, and n + 1 offsets per piece.
  auto index = [](size_t k0, size_t k1, int64_t* out) {
    for (size_t k = k0; k < k1; ++k) out[k - k0] = int64_t(k);
  };
  f.computed<int64_t>(f.root(), "Offsets", H5T_STD_I64LE, H5T_NATIVE_INT64, 1, rows.first + piece, n + 1,
                      rows.total + pieces, index);
  f.computed_points<int64_t>(f.root(), "Connectivity", H5T_STD_I64LE, H5T_NATIVE_INT64, 1, n, index);
  f.computed_points<uint8_t>(f.root(), "Types", H5T_STD_U8LE, H5T_NATIVE_UINT8, 1, n,
                             [](size_t k0, size_t k1, uint8_t* out) { std::fill(out, out + (k1 - k0), 1); });  // VTK_VERTEX
  if (o.position == "float") {
    f.computed_points<float>(f.root(), "Points", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, 3, n,
                             [&](size_t k0, size_t k1, float* out) {
                               for (size_t i = 3 * k0; i < 3 * k1; ++i) out[i - 3 * k0] = float(s.pos[i]);
                             });
  } else {
    f.points(f.root(), "Points", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 3, s.pos.data(), n);
  }
  Handle pd(H5Gcreate2(f.root(), "PointData", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  need(pd.ok(), path, "create PointData");
  for (const std::string& field : o.fields) {
    if (field == "velocity") {
      f.points(pd, "velocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 3, s.vel.data(), n);
    } else if (field == "speed") {
      f.computed_points<double>(pd, "speed", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, n,
                                [&](size_t k0, size_t k1, double* out) {
                                  for (size_t k = k0; k < k1; ++k) out[k - k0] = s.speed(k);
                                });
    } else if (field == "density") {
      f.points(pd, "density", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, s.rho.data(), n);
    } else if (field == "pressure") {
      f.points(pd, "pressure", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, s.p.data(), n);
    } else if (field == "type") {
      f.points(pd, "type", H5T_STD_U8LE, H5T_NATIVE_UINT8, 1, s.type.data(), n);
    } else if (field == "id") {
      f.points(pd, "id", H5T_STD_U32LE, H5T_NATIVE_UINT32, 1, s.id.data(), n);
    } else {
      throw std::runtime_error(path + ": no field " + field);
    }
  }
  if (exact_cells) {
    f.points(pd, "cell", H5T_STD_I32LE, H5T_NATIVE_INT32, 3, s.cell.data(), n);
    f.points(pd, "offset", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, 3, s.offset.data(), n);
  }
  pd.close();
  f.close();
  if (rows.piece == 0) std::filesystem::rename(tmp, path);
}

#else  // built without HDF5

bool hdf5_frames_available() { return false; }
bool hdf5_frames_parallel() { return false; }
void write_vtkhdf(const std::string& path, const Snapshot&, const VtkHdfOptions&, const void*) {
  throw std::runtime_error(path + ": this build has no HDF5 (install libhdf5-openmpi-dev and rebuild)");
}

#endif

void VtkHdfSeries::add(double time, const std::string& name) { frames_.push_back({time, name}); }

void VtkHdfSeries::write() const {
  nlohmann::json files = nlohmann::json::array();
  for (const Frame& f : frames_) files.push_back({{"name", f.name}, {"time", f.time}});
  const nlohmann::json j = {{"file-series-version", "1.0"}, {"files", files}};
  write_file_atomic(path_, j.dump(1) + "\n");
}

void VtkHdfSeries::load_until(double t) {
  frames_.clear();
  std::ifstream in(path_);
  if (!in) return;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("files")) throw std::runtime_error(path_ + ": not a file series");
  for (const auto& f : j["files"]) {
    const double time = f.at("time").get<double>();
    if (time <= t + 1e-12 * std::max(1.0, std::fabs(t))) frames_.push_back({time, f.at("name").get<std::string>()});
  }
}

}  // namespace gridsph
