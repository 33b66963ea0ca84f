#pragma once
// Reads back what io/vtkhdf_writer writes: a VTKHDF UnstructuredGrid of vertex cells, every
// piece, into a Snapshot (positions, and whichever of velocity, density, pressure, type and id it
// holds; HDF5 converts Float32 points to double). For the live view's replay and
// `gridsph convert`.
#include <string>

#include "model/snapshot.hpp"

namespace gridsph {

// dim: the case's dimension (the file stores 3 components). Fields the file lacks are left at 0
// (type: fluid; id: the point's index). Throws std::runtime_error naming the file when it is
// missing or not such a frame, or when this build has no HDF5.
Snapshot read_vtkhdf(const std::string& path, int dim);

}  // namespace gridsph
