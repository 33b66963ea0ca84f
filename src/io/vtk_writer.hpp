#pragma once
// Particle frames for ParaView: VTK XML PolyData (.vtp) with raw binary appended data, and a
// .pvd collection listing every frame with its time.
//
// .vtp layout (header_type="UInt64", byte_order="LittleEndian", every array "appended"):
//   Points    Float64 x3  absolute positions [m] (origin included, as in the Snapshot)
//   Verts     one vertex cell per point (connectivity, offsets: Int64) so points render as glyphs
//   PointData velocity Float64 x3 [m/s], density Float64 [kg/m^D], pressure Float64 [Pa],
//             type UInt8 (0 fluid, 1 boundary), id UInt32, speed Float64 |v| [m/s]
// Both files are written to path + ".tmp" and renamed, so a crash never leaves a half file.
#include <string>
#include <vector>

#include "model/snapshot.hpp"

namespace gridsph {

// Throws std::runtime_error on I/O failure or an inconsistent Snapshot (array sizes). Writes the
// snapshot's own particles (Snapshot::size()), not its ghosts.
void write_vtp(const std::string& path, const Snapshot& s);

// Points with named Float64 point arrays (comps values per point each), in the same layout:
// `gridsph check --normals` writes the wall particles' normals this way.
struct PointArray {
  std::string name;
  int comps = 1;
  std::vector<double> values;  // comps per point
};
void write_points_vtp(const std::string& path, const std::vector<double>& pos3, const std::vector<PointArray>& arrays);

// A decomposed run's frame: the .pvtp (VTK's parallel PolyData) that lists each process's piece
// (its own .vtp, named relative to the .pvtp's folder), with the arrays write_vtp writes.
void write_pvtp(const std::string& path, const std::vector<std::string>& pieces);

// The .pvd collection of a run. Frame names are stored as given and resolved by ParaView
// relative to the .pvd's directory. write() rewrites the whole file each time (atomically),
// so an interrupted run still leaves a valid collection of the frames written so far.
class PvdWriter {
 public:
  struct Frame {
    double time;
    std::string file;
  };

  explicit PvdWriter(std::string pvd_path);

  void add(double time, const std::string& relative_vtp_name);
  void write() const;

  // Reads a .pvd written by this class (one <DataSet timestep=".." file=".."/> per line).
  // Throws std::runtime_error if the file is missing or holds no parsable collection.
  static PvdWriter load(const std::string& pvd_path);
  // Resumed runs: drop the frames later than t (keeps time <= t + 1e-12 * max(1, |t|)).
  void truncate_after(double t);

  const std::string& path() const { return path_; }
  const std::vector<Frame>& frames() const { return frames_; }

 private:
  std::string path_;
  std::vector<Frame> frames_;
};

}  // namespace gridsph
