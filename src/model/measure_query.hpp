#pragma once
// What the run loop asks a solver to measure at one step, and what the solver answers: the raw
// sums of the fluid around sample points and through flow gates, taken on the solver's own
// backend from its own particle arrays (no snapshot crosses to the host). measure/measures.hpp
// turns the sums into the values of the case's [[measure.*]] tables.
//
// Both answers add up exactly over the processes of a decomposed run, so that a measure is
// bit-identical for any rank count:
//  - a point is summed by the one process that owns its cell, over its own fluid particles and
//    its ghosts (which hold every neighbour); every other process answers exact zeros;
//  - a gate's and a wall part's sums are over owned fluid particles, each contribution rounded to
//    a whole number of quanta, so they are integers and their sum does not depend on its order.
#include <cstdint>
#include <vector>

namespace gridsph {

// A flat piece of the flow's cross-section, with the slab of fluid around it that is counted: a
// fluid particle j whose projection on the plane lies inside the piece contributes
// V_j (v_j . normal) w_j to the volume flow (m^3/s; m^2/s in 2D) and m (v_j . normal) w_j to the
// mass flow (kg/s; kg/(m s) in 2D), w_j a smooth weight of its distance from the plane that is 0
// beyond half_thickness and integrates to 1 across the slab (core/measure_sums.hpp).
struct FlowGate {
  double centre[3] = {0, 0, 0};  // absolute [m]
  double normal[3] = {0, 0, 0};  // unit
  double u[3] = {0, 0, 0};       // unit, in the plane (2D: the one tangent)
  double w[3] = {0, 0, 0};       // unit, in the plane, normal to u (3D only)
  double half_u = 0;             // rectangle: half extents along u and w [m]
  double half_w = 0;
  double radius = 0;             // > 0: a disc of this radius instead of the rectangle [m]
  double half_thickness = 0;     // [m]
  double volume_quantum = 0;     // one unit of the integer volume sum [m^3/s]
  double mass_quantum = 0;       // one unit of the integer mass sum [kg/s]
};

// A part of the walls: the boundary particles inside an axis-aligned box. Its sums are the force
// the fluid exerts on them (minus the fluid particles' accelerations from their pairs with them,
// times m: N, or N/m in 2D) and its moment about `about` (N m; N m/m in 2D: about z), each pair's
// contribution rounded to a whole number of quanta.
struct ForcePart {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};  // absolute [m]
  double about[3] = {0, 0, 0};                  // absolute [m]
  double force_quantum = 0;                     // [N]
  double moment_quantum = 0;                    // [N m]
};

// The dam break's gauges of the fluid as a whole (measure/gauges.hpp): the surge front, the
// residual column and the totals. Positions are in the case frame (absolute minus `origin`).
//  - The front is the largest x, and the column top the largest vertical coordinate among those
//    with x in [column_lo, column_hi], over the non-stray fluid particles: those with at least
//    `need` fluid neighbours (ghosts included, itself not) closer than the kernel's support,
//    distances taken in double from the policy's positions. Maxima are exact in any order.
//  - The sums of 0.5 m |v|^2, of the position and the count of own fluid particles, each term cut
//    into kTotalLimbs integers (core/fluid_totals.hpp) so that they add up exactly in any order:
//    the totals are the same for any thread or process count.
struct FluidTotals {
  bool on = false;
  double origin[3] = {0, 0, 0};  // the case origin, absolute [m]
  double support2 = 0;           // the kernel's support, squared [m^2]
  int need = 0;                  // neighbours a particle needs to count for the front and column
  double column_lo = 0, column_hi = 0;  // the column's band of x, case frame [m]
  double mass = 0;               // of one fluid particle [kg]
  int energy_exp = 0;            // the energy's top limb counts units of 2^energy_exp [J]
  int position_exp = 0;          // the position's top limb counts units of 2^position_exp [m]
};

struct MeasureQuery {
  std::vector<double> points;  // 3 per point, absolute [m]
  std::vector<FlowGate> gates;
  std::vector<ForcePart> parts;
  FluidTotals totals;
  size_t n_points() const { return points.size() / 3; }
};

// Per point, kPointSums values: sum_j V_j W_ij (the kernel sum, the Shepard denominator), then
// sum_j V_j W_ij p_j, sum_j V_j W_ij rho_j, and sum_j V_j W_ij v_j (3 components, unused ones 0),
// over fluid particles j within the kernel's support, V_j = m / rho_j, W the run's kernel.
constexpr int kPointSums = 6;
// Per gate, 2 integers: the volume flow and the mass flow in quanta.
constexpr int kGateSums = 2;
// Per wall part, 6 integers: the force (x, y, z) and the moment (about x, y, z; 2D: z only, the
// others 0) in quanta.
constexpr int kPartSums = 6;
// The fluid's totals: kTotalLimbs integers per sum (the kinetic energy, then the position's x, y,
// z), then the count of own fluid particles; and 2 maxima, the front and the column top (-inf
// where no particle qualifies).
constexpr int kTotalLimbs = 3;
constexpr int kTotalSums = 4 * kTotalLimbs + 1;
constexpr int kTotalMaxima = 2;

struct MeasureSums {
  std::vector<double> points;  // kPointSums per point
  std::vector<int64_t> gates;  // kGateSums per gate
  std::vector<int64_t> parts;  // kPartSums per wall part
  std::vector<int64_t> totals;      // kTotalSums, when the query asks for them
  std::vector<double> totals_max;   // kTotalMaxima, when the query asks for them
};

}  // namespace gridsph
