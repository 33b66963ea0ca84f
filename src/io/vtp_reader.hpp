#pragma once
// Reads back what io/vtk_writer writes: a .vtp of VTK XML PolyData with raw appended data
// (header_type UInt64, little endian), into a Snapshot (positions, velocity, density, pressure,
// type, id), for the live view's replay and `gridsph convert`. It reads our own layout only: the
// arrays by name, in any order, Float64 or Float32 (UInt8 type, UInt32 id); any other file is
// refused with a message naming it.
#include <string>

#include <cstddef>  // snapshot.hpp uses size_t

#include "model/snapshot.hpp"

namespace gridsph {

// dim: the case's dimension (a .vtp has none); the snapshot's t and step are left 0.
// Throws std::runtime_error on a missing, truncated or foreign file.
Snapshot read_vtp(const std::string& path, int dim);

}  // namespace gridsph
