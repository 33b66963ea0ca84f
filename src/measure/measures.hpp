#pragma once
// The case's measures ([[measure.point]], [[measure.elevation]], [[measure.flow]]) as the solver
// is asked for them: each measure compiled once into its sample points and flow gates (absolute
// coordinates) and the columns of its CSV, and the step's raw sums (model/measure_query.hpp)
// turned into its row. No particle data is read here: the sums come from the solver's backend.
//
// Columns (SI units; "_k" after a name when a measure has more than one point or line, k from 0):
//   point      t, step, then per point p_k [Pa], rho_k [kg/m^D], vx_k, vy_k (, vz_k) [m/s]:
//              the Shepard-normalised interpolation sum_j V_j W_ij f_j / sum_j V_j W_ij over fluid
//              particles, W the run's kernel; NaN where sum_j V_j W_ij < dry_threshold (dry).
//              With a sensor face, the values are the means over its samples (a lattice of spacing
//              <= dx/2 on the disc or square, a segment in 2D): p counts a dry sample as 0 (no
//              load on that part of the face), rho and v are the wet samples' means; NaN when all
//              are dry.
//   elevation  t, step, then per line eta_k [m]: the highest height on the line at which the
//              kernel sum falls through `threshold`, in the case frame; NaN when the kernel sum is
//              below it all along the line. Found in two passes: samples 2 dx apart along the
//              whole line, then dx/4 apart between the highest of them at or above the threshold
//              and the one above it (linear between those); so a sheet of water thinner than
//              about 2 dx above the surface can go unseen.
//   flow       t, step, Q [m^3/s; m^2/s in 2D], mass_flow [kg/s; kg/(m s) in 2D]: the sums of
//              V_j (v_j . n) w_j and m (v_j . n) w_j over fluid particles whose projection lies
//              on the gate, w_j the 1D cubic spline of their distance from it whose support is
//              the slab's `thickness` (integral 1 across it); rounded per particle to 2^-36 of
//              V0 c0 / thickness, so that they add up exactly in any order.
//   force      t, step, Fx, Fy (, Fz) [N; N/m in 2D], then Mz (3D: Mx, My, Mz) [N m; N m/m in 2D]:
//              the force of the fluid on the boundary particles in the box, minus m times the
//              acceleration each fluid particle gets from its pairs with them (the run's wall
//              model: the repulsive walls' pressure mirror and repulsion, or dbc/mdbc's pressure
//              and viscosity), and its moment about `about`; per pair rounded to 2^-36 of
//              m c0^2 / h (and that times h), summed exactly in any order.
#include <cstdint>
#include <string>
#include <vector>

#include "model/case_config.hpp"
#include "model/measure_query.hpp"
#include "model/solver_setup.hpp"

namespace gridsph {

struct CompiledMeasure {
  enum Kind { point, elevation, flow, force };
  Kind kind = point;
  MeasureCommon common;
  std::vector<std::string> columns;  // t, step, values
  std::vector<double> points;        // sample points, 3 per point, absolute
  std::vector<FlowGate> gates;
  std::vector<ForcePart> parts;
  int targets = 0;                   // points or lines (flow: 1)
  int samples = 1;                   // sample points per target
  double threshold = 0;              // dry_threshold or the elevation's threshold
  double z0 = 0, dz = 0;             // elevation: the first coarse sample's height (case frame) and spacing
  static constexpr int kRefine = 8;  // elevation: fine intervals per coarse one
  std::vector<double> line_xy;       // elevation: the lines' horizontal coordinates, absolute (2 per line)
  int dim = 2;
  double origin_up = 0;              // elevation: the case origin on the vertical axis

  // Elevation: the second pass's points, kRefine - 1 per line between the coarse samples that
  // bracket its crossing (at the first coarse sample where none does), from the first pass's sums.
  std::vector<double> fine_points(const double* point_sums) const;
  // The row's values after t and step, from this measure's share of the sums (and of the second
  // pass's, for an elevation).
  std::vector<double> values(const double* point_sums, const int64_t* gate_sums, const int64_t* part_sums,
                             const double* fine_sums = nullptr) const;
};

// Every measure of the case, in the order point, elevation, flow, force (each in file order).
// Throws InputError where a force's box holds no boundary particle of the setup.
std::vector<CompiledMeasure> compile_measures(const CaseConfig& cfg, const SolverSetup& setup);

// The query of the measures `which` (indices into ms), and where each one's sums start in it.
struct MeasureBatch {
  MeasureQuery query;
  std::vector<size_t> point_at, gate_at, part_at;  // per entry of `which`: first point, gate, wall part
};
MeasureBatch batch_of(const std::vector<CompiledMeasure>& ms, const std::vector<size_t>& which);

}  // namespace gridsph
