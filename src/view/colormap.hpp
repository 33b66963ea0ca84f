#pragma once
// What the particles are coloured by, the colour map, and the range a frame is coloured over.
//
// The rule (the tests' independent rendering uses it too): a fluid particle's value v (speed
// |v|, pressure p, density rho, or the distance to double's particle of the same id) maps to
// u = (v - lo) / (hi - lo), clamped to [0, 1], and to entry min(floor(256 u), 255) of viridis
// (matplotlib's 256 colours, kViridis). [lo, hi] is the range of v over the frame's fluid
// particles, with lo = 0 for speed, pressure and distance; hi = lo + 1 when the range is empty.
// Boundary particles are drawn in kBoundaryRgb, the background is kBackgroundRgb.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gridsph::view {

enum class ColorField { speed, pressure, density, distance };

const char* field_name(ColorField f);   // "speed", ...
const char* field_label(ColorField f);  // "speed |v| [m/s]", ...
// Throws std::invalid_argument for an unknown name.
ColorField parse_field(const std::string& name);
// The next colouring for the 'c' key; distance only when it is available.
ColorField next_field(ColorField f, bool distance_available);

extern const std::array<std::array<uint8_t, 3>, 256> kViridis;
constexpr std::array<uint8_t, 3> kBackgroundRgb{33, 33, 38};
constexpr std::array<uint8_t, 3> kBoundaryRgb{140, 140, 148};

struct FieldRange {
  double lo = 0, hi = 1;
};
// The range over values[0 .. n) by the rule above (lo = 0 unless f is density).
FieldRange field_range(ColorField f, const float* values, size_t n, size_t stride);
// The same rule from the min and max of the finite values (lo > hi: there were none).
FieldRange field_range(ColorField f, double min_value, double max_value);

// Colour of value v in [lo, hi] by the rule above (the colour bar and the tests use it).
std::array<uint8_t, 3> color_of(double v, const FieldRange& r);

// Tick values for the colour bar: lo, hi and a few round values between.
std::vector<double> bar_ticks(const FieldRange& r, int max_ticks = 6);

}  // namespace gridsph::view
