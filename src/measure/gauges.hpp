#pragma once
// Dam-break gauges measured on a Snapshot, one row of gauges.csv per output time.
//
// Columns, in order (all in SI units; positions in the case frame, i.e. with the case origin
// subtracted; "fluid" means the first n_fluid particles of the snapshot; "vertical" is the last
// axis: y in 2D, z in 3D):
//   t         simulated time [s]
//   T         dimensionless time t * sqrt(2 g / a) [-]; NaN if a == 0 or g == 0
//   x_front   surge front: the largest x of a fluid particle's centre among fluid particles with
//             at least front_min_neighbours fluid neighbours within the kernel's support (2h;
//             3h for the quintic; "within 2h" below means the same) (so lone droplets and
//             splashes ahead of the front do not count), plus 0.5 dx (the water's edge, so the
//             initial column reports Z = 1) [m]; NaN if none qualifies
//   Z         x_front / a [-]; NaN if a == 0
//   h_column  residual column height at the back wall: the largest vertical coordinate of a
//             particle centre among the same non-stray fluid particles whose x lies in
//             [column_wall_x, column_wall_x + band] (band = column_band, or 2 dx when 0), plus
//             0.5 dx (the particle's half spacing, so a full column of height 2a reports 2a) [m];
//             0 if no particle is in the band
//   H         h_column / (2 a) [-]; NaN if a == 0
//   p_<name>  pressure at each probe point, in the order of GaugeSpec::probes: the Shepard-
//             normalised kernel interpolation sum_j V_j p_j W_ij / sum_j V_j W_ij, V_j = m / rho_j,
//             over fluid particles within 2h, W the run's kernel (scheme.kernel) [Pa]; NaN if no fluid particle
//             is within 2h of the probe
//   E_kin     kinetic energy of the fluid, sum 0.5 m |v|^2 [J, or J/m in 2D, J/m^2 in 1D]
//   x_com, y_com (, z_com in 3D)
//             centre of mass of the fluid [m] (all fluid particles carry the same mass);
//             NaN if there is no fluid. 1D and 2D have x_com, y_com; 3D adds z_com.
// Velocities are the snapshot's (the leapfrog's half-step velocities).
// The neighbour search is a hashed cell grid of cell size 2h (the support) in double: O(N) per call.
#include <string>
#include <vector>

#include "model/case_config.hpp"
#include "model/run_group.hpp"
#include "model/snapshot.hpp"
#include "model/solver_setup.hpp"

namespace gridsph {

struct GaugeContext {
  int dim = 2;
  double origin[3] = {0, 0, 0};  // case origin [m], subtracted from the snapshot's positions
  double h = 0;                  // smoothing length [m]
  double dx = 0;                 // particle spacing [m]
  double mass = 0;               // mass of one fluid particle [kg, or kg/m^(3-D)]
  double g = 0;                  // |gravity| [m/s^2]
  KernelKind kernel = KernelKind::cubic;  // the run's kernel (the probes' W, the support of the neighbour counts)
};

// The context of a case: its origin, dx, and h, mass, |g| and the kernel as the particle builder
// derived them.
GaugeContext make_gauge_context(const CaseConfig& cfg, const SolverSetup& setup);

std::vector<std::string> gauge_columns(const GaugeSpec& spec, int dim);

// One row matching gauge_columns(spec, ctx.dim). Throws std::invalid_argument if h <= 0,
// ctx.dim is not 1, 2 or 3, or the snapshot's arrays are shorter than its counts.
std::vector<double> measure_gauges(const Snapshot& s, const GaugeSpec& spec, const GaugeContext& ctx);

// The same in two halves, for a decomposed run: what one process measures of its own fluid
// particles (the snapshot's ghosts, after them, count as neighbours only), combined over the
// processes with gauge_partial_ops (max of the front and the column top, sums of the energy,
// the centre of mass and the probes' Shepard sums), then turned into the row. The maxima are
// exact; the sums agree with a single process's to rounding.
std::vector<double> gauge_partial(const Snapshot& s, const GaugeSpec& spec, const GaugeContext& ctx);
std::vector<RunGroup::Op> gauge_partial_ops(const GaugeSpec& spec);
std::vector<double> gauge_row(double t, const std::vector<double>& combined, const GaugeSpec& spec,
                              const GaugeContext& ctx);

}  // namespace gridsph
