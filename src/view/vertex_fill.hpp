#pragma once
// The host path from a frame to the vertex buffer: 4 floats per particle, fluid first then
// boundary (the Snapshot's order): x, y, z minus the view origin (so that float keeps the
// detail of a case far from the coordinate origin) and the value the particle is coloured by
// (0 for boundary particles). device_frames.hpp describes the device path to the same layout.
#include <vector>

#include <cstddef>  // snapshot.hpp uses size_t

#include "model/snapshot.hpp"
#include "view/colormap.hpp"

namespace gridsph::view {

constexpr int kFloatsPerVertex = 4;

// distance: per particle (by index), for ColorField::distance; may be empty otherwise.
// Returns the colouring range over the fluid particles (colormap.hpp's rule).
FieldRange fill_vertices(const Snapshot& s, ColorField f, const std::vector<double>& distance,
                         const double origin[3], std::vector<float>& out);

// Bounding box of all particles (absolute positions).
void bounding_box(const Snapshot& s, double lo[3], double hi[3]);

// Particles outside the box [lo, hi] (absolute positions).
long long count_outside(const Snapshot& s, const double lo[3], const double hi[3]);

}  // namespace gridsph::view
