#pragma once
// Particle frames as VTKHDF: VTK's own HDF5 layout, which vtkHDFReader (VTK >= 9.1, ParaView >=
// 5.10) opens without a plugin. One file per frame holds every particle of every process: in a
// decomposed run all processes write it together (parallel HDF5 over MPI-IO), each its own
// piece. Frames are named .hdf, the extension ParaView 5.11 (Debian 12's) opens with its VTKHDF
// reader; later versions also take .vtkhdf.
//
// Layout (an UnstructuredGrid of vertex cells, one piece per process, in rank order):
//   /VTKHDF                attributes Version = [1, 0], Type = "UnstructuredGrid"; and, for
//                          `position = "exact"` in a grid mode, GridOrigin (3) and CellSize
//     NumberOfPoints, NumberOfCells, NumberOfConnectivityIds   Int64, one per piece
//     Points               Float64 (or Float32 with position = "float") n x 3, absolute [m]
//     Types                UInt8, 1 (VTK_VERTEX) per point
//     Connectivity         Int64, the piece's own point indices 0 .. n-1
//     Offsets              Int64, n + 1 per piece: 0 .. n
//     PointData/           the chosen fields: velocity Float64 x3 [m/s], speed Float64 [m/s],
//                          density Float64 [kg/m^D], pressure Float64 [Pa], type UInt8 (0 fluid,
//                          1 boundary), id UInt32; with position = "exact" in a grid mode also
//                          cell Int32 x3 and offset Float32 x3, from which
//                          Points = GridOrigin + cell * CellSize + offset exactly as the run
//                          holds it
// Datasets are chunked and deflated when compression > 0. Uncompressed, each process writes its
// rows in blocks of about 4 MiB (docs/performance.md, "Frames: vtp and HDF5"). The file is
// written to path + ".tmp" and renamed, so a crash never leaves a half file. One file per frame,
// not one per run with a time axis: ParaView 5.11 reads no VTKHDF time steps (VTK 9.3 brought
// them), and a kill mid-write loses one frame, not the run's.
#include <string>
#include <vector>

#include "model/snapshot.hpp"

namespace gridsph {

struct VtkHdfOptions {
  std::vector<std::string> fields;   // out of output_field_names() (model/case_config.hpp)
  std::string position = "double";   // double | float | exact
  int compression = 0;               // deflate level, 0: none
};

// Whether this build can write HDF5 frames, and whether several processes can write one
// together (an HDF5 built for MPI).
bool hdf5_frames_available();
bool hdf5_frames_parallel();

// Writes the snapshot's own particles. mpi_comm: null for one process, else a pointer to the
// MPI_Comm of the processes that all call this together (collective). Throws
// std::runtime_error on failure.
void write_vtkhdf(const std::string& path, const Snapshot& s, const VtkHdfOptions& o, const void* mpi_comm);

// ParaView's file series (frames.hdf.series): a JSON list of the frames and their times,
// rewritten atomically after every frame. Frame names are relative to the series' folder.
class VtkHdfSeries {
 public:
  struct Frame {
    double time;
    std::string name;
  };
  explicit VtkHdfSeries(std::string path) : path_(std::move(path)) {}
  void add(double time, const std::string& name);
  void write() const;
  // A resumed run: the series as written, without the frames later than t (all of them with
  // t = infinity); none when there is no file yet.
  void load_until(double t);
  const std::string& path() const { return path_; }
  const std::vector<Frame>& frames() const { return frames_; }

 private:
  std::string path_;
  std::vector<Frame> frames_;
};

}  // namespace gridsph
