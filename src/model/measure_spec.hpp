#pragma once
// The case's [[measure.point]], [[measure.elevation]], [[measure.flow]] and [[measure.force]] tables as read (case
// frame, SI units). measure/measures.hpp turns them into solver queries and CSV rows.
#include <array>
#include <string>
#include <vector>

namespace gridsph {

using MeasureVec = std::array<double, 3>;

// When a measure is taken: at the first step of every interval of `seconds` of simulated time
// (seconds > 0), or every `steps`-th step (steps > 0). The steps are the run's own: measuring never
// shortens or moves a step, so a run measures exactly as it runs without measures.
struct MeasureEvery {
  double seconds = 0;
  long long steps = 0;
};

// What every measure has: its name (the file measure/NAME.csv), its rate, and an optional
// reference data file for `gridsph plot` (a CSV whose first column is t; absolute path), of which
// only the columns named in reference_columns are drawn where it names any (one file of an
// experiment's many sensors serves each sensor's measure).
struct MeasureCommon {
  std::string name;
  MeasureEvery every;
  std::string reference;
  std::vector<std::string> reference_columns;
};

// Pressure, density and velocity at points: the Shepard-normalised kernel interpolation over fluid
// particles. The points are `at`, or n points evenly from `from` to `to` (ends included).
struct PointMeasure : MeasureCommon {
  std::vector<MeasureVec> at;
  MeasureVec from{0, 0, 0}, to{0, 0, 0};
  int n = 0;
  double dry_threshold = 0.2;  // sum_j V_j W_ij below it: the point is dry (NaN)
  // A sensor face centred on each point: none, a disc or a square of edge/diameter face_size, with
  // the given normal (in 2D both are a segment across the normal).
  std::string face = "none";   // none | disc | square
  double face_size = 0;
  MeasureVec face_normal{0, 0, 0};
};

// The free-surface height on vertical lines at `at` (the horizontal coordinates: x in 2D, (x, y)
// in 3D), from the kernel sum along the line: the highest place where it falls through `threshold`.
struct ElevationMeasure : MeasureCommon {
  std::vector<MeasureVec> at;  // dim - 1 coordinates each
  double threshold = 0.5;
  double from = 0, to = 0;     // the vertical range searched; from == to: the domain's
};

// Volume and mass flow through a rectangle (2D: a segment) or a disc, counted over the fluid in a
// slab of `thickness` around it.
struct FlowMeasure : MeasureCommon {
  MeasureVec centre{0, 0, 0};
  MeasureVec normal{0, 0, 0};
  std::vector<double> size;  // 2D: {length}; 3D rectangle: {a, b} along the two other axes (normal on an axis)
  double radius = 0;         // 3D disc
  double thickness = 0;      // 0: 4 dx
};

// The force (and moment) of the fluid on the boundary particles inside a box: a face of the tank,
// a [[wall]] obstacle.
struct ForceMeasure : MeasureCommon {
  MeasureVec min{0, 0, 0}, max{0, 0, 0};
  MeasureVec about{0, 0, 0};  // the moment's point (default: the box's centre)
};

struct MeasureSpecs {
  std::vector<PointMeasure> points;
  std::vector<ElevationMeasure> elevations;
  std::vector<FlowMeasure> flows;
  std::vector<ForceMeasure> forces;
  bool empty() const { return points.empty() && elevations.empty() && flows.empty() && forces.empty(); }
};

}  // namespace gridsph
