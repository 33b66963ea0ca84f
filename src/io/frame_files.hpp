#pragma once
// A run folder's frames in either format: the list (frames.pvd for vtp frames, else
// frames.hdf.series for HDF5 ones) and one frame read back into a Snapshot. For the live view's
// replay and `gridsph convert`.
#include <string>
#include <vector>

#include "io/vtk_writer.hpp"
#include "model/snapshot.hpp"

namespace gridsph {

// The frames of run folder `dir` with their times, file names resolved against dir; empty when
// it has written none. Throws std::runtime_error when the list is not readable.
std::vector<PvdWriter::Frame> run_frame_list(const std::string& dir);

// A .vtp (io/vtp_reader.hpp), a decomposed run's .pvtp (its pieces joined) or a .hdf
// (io/vtkhdf_reader.hpp) frame, by its extension.
Snapshot read_frame(const std::string& path, int dim);

}  // namespace gridsph
