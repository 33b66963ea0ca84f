#pragma once
// CaseConfig -> SolverSetup: the initial particles on the dx lattice (absolute coordinates) and
// the derived constants (h, mass, c0, B, wall force, cell grid).
#include <cstddef>
#include <vector>

#include "case/case_geometry.hpp"
#include "model/case_config.hpp"
#include "model/solver_setup.hpp"

namespace gridsph {

struct GeometryPartReport;  // case/geometry_parts.hpp

// Throws InputError when the case cannot run (no fluid particle left, no sound speed). `parts`,
// when given, receives what each [[geometry]] part added (for `gridsph check`).
SolverSetup build_setup(const CaseConfig& c, std::vector<GeometryPartReport>* parts = nullptr);

// Sum over the infinite dx-lattice in `dim` dimensions of W(|k dx|), W the kernel of that kind
// (summed over its support, 2h or 3h). A full lattice of particles of mass m has summation
// density m * S, so m = rho0 / S gives rho0 exactly.
double lattice_kernel_sum(int dim, double dx, double h, KernelKind kernel = KernelKind::cubic);
// The factor that makes the laminar viscosity of Morris et al. exact for a quadratic velocity
// field on the initial lattice (particle volume `volume` = m / rho0): its discrete second moment
// differs from the integral's -D by a few per cent at h = 1.3 dx, an error that does not shrink
// with dx at a fixed h/dx (docs/physics.md).
double laminar_lattice_factor(int dim, double dx, double h, KernelKind kernel, double volume);

// The hydrostatic initial density of a fluid particle at `p` (case frame) for a continuity
// density: rho0 (1 + rho0 g depth / B)^(1/gamma), the Tait equation (14) solved for
// p = rho0 g depth. depth = top - p[vertical], the top being the highest max on the vertical
// (last) axis among the fluid boxes whose horizontal extent (the other axes, closed) contains p;
// in 1D every fluid box counts. g = |gravity|; rho0 without gravity or without such a box.
double hydrostatic_density(const std::vector<Box>& fluid, int dim, const Vec3d& p, double rho0, double g, double B,
                           double gamma);

// What `gridsph check` prints about a case.
struct CaseSummary {
  size_t n_fluid = 0, n_boundary = 0;
  double h = 0, c0 = 0, B = 0, mass = 0;
  // courant * h / (c0 (1 + 0.6 alpha)): the viscous/acoustic time-step limit of the paper,
  // h / (c + 0.6 (alpha c + beta max mu)), with the fluid at rest (c = c0, mu = 0). The force
  // limit only matters once the fluid accelerates, so a run takes about this dt throughout
  // (measured on the shipped cases: within 10 %). A fixed time.dt > 0 is returned as it is.
  double dt_estimate = 0;
  // t_end / dt_estimate, plus one step per output time (the step before each is shortened to
  // land on it).
  double steps_estimate = 0;
  double memory_bytes = 0;  // (n_fluid + n_boundary) * bytes_per_particle
};

CaseSummary summarize(const CaseConfig& c, const SolverSetup& s, double bytes_per_particle = kBytesPerParticle);

}  // namespace gridsph
