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
// Velocities are the leapfrog's half-step velocities, as the frames show them.
//
// The solver measures them on its own backend, from its own particle arrays (no snapshot crosses
// to the host): the probes are Shepard sums at points, as [[measure.point]]'s, and the rest are
// the fluid's totals (model/measure_query.hpp, core/fluid_totals.hpp). The maxima are exact and
// the sums are integers, so a row is the same for any thread count and any process count.
#include <string>
#include <vector>

#include "model/case_config.hpp"
#include "model/measure_query.hpp"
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
  double c0 = 1;                 // speed of sound [m/s]: with the mass, the scale of the energy's integers
  double extent = 1;             // the largest |coordinate| of the domain, case frame [m]: the positions' scale
};

// The context of a case: its origin, dx, and h, mass, |g| and the kernel as the particle builder
// derived them.
GaugeContext make_gauge_context(const CaseConfig& cfg, const SolverSetup& setup);

std::vector<std::string> gauge_columns(const GaugeSpec& spec, int dim);

// What the solver is asked for a row: the probes as points, and the fluid's totals.
MeasureQuery gauge_query(const GaugeSpec& spec, const GaugeContext& ctx);

// The row at time t, matching gauge_columns(spec, ctx.dim), from the solver's answer to
// gauge_query (summed over the processes of a decomposed run: points and totals added, maxima
// taken).
std::vector<double> gauge_row(double t, const MeasureSums& sums, const GaugeSpec& spec, const GaugeContext& ctx);

}  // namespace gridsph
