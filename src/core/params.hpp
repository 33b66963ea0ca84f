#pragma once
// Physical and numerical constants of one run, in double, as derived from a case file.
// Plain aggregate: copied by value to the GPU and converted once to each policy's arithmetic type
// (see constants.hpp), so no kernel ever reads a double it does not need.
#include "core/physics/scheme_kinds.hpp"

namespace gridsph {

struct PhysicsParams {
  double dx = 0;             // initial particle spacing [m]
  double h = 0;              // smoothing length [m]; kernel support is 2h
  double mass = 0;           // particle mass [kg] (per unit length^(3-D) in 1D/2D)
  double rho0 = 1000;        // reference density [kg/m^D]
  double c0 = 0;             // reference speed of sound [m/s]
  double gamma = 7;          // Tait exponent, eq. (14)
  double B = 0;              // Tait stiffness c0^2 rho0 / gamma [Pa]
  double alpha = 1.0;        // artificial viscosity, eq. (8)
  double beta = 1.0;         // artificial viscosity, eq. (8)
  double phi = 0;            // the small length of eq. (9), default 0.1 h [m]
  double gravity[3] = {0, 0, 0};  // [m/s^2]
  double wall_D = 0;         // boundary repulsion strength D [m^2/s^2]
  double wall_r0 = 0;        // boundary repulsion range r0 [m]
  bool clamp_negative_pressure = true;  // p = max(p, 0): no tension at the free surface
  double laminar_lattice = 1;  // the laminar term's lattice factor (laminar_lattice_factor)
  double p_background = 0;   // added to every EOS pressure (flows without a free surface) [Pa]
  bool wall_viscosity = false;          // artificial viscosity also against (resting) wall particles
  double courant = 0.2;      // dt = courant * min(dt_force, dt_viscous)
  double rho_min = 0;        // a fluid particle whose density leaves [rho_min, rho_max] is removed
  double rho_max = 1e300;    //   (as DualSPHysics' RhopOut) [kg/m^D]
  // The scheme (case file [scheme], core/physics/scheme_kinds.hpp); the defaults are the paper's.
  KernelKind kernel = KernelKind::cubic;
  DensityKind density = DensityKind::summation;
  DiffusionKind diffusion = DiffusionKind::none;
  double diffusion_delta = 0.1;  // delta of the density-diffusion term
  ViscosityKind viscosity = ViscosityKind::artificial;
  double nu = 1e-6;              // kinematic viscosity of the laminar term [m^2/s]
  IntegratorKind integrator = IntegratorKind::leapfrog;
  int verlet_every = 40;         // Verlet: an Euler step every N steps
  TimeStepKind time_step = TimeStepKind::monaghan;
  WallKind walls = WallKind::repulsive;
  WallSlip wall_slip = WallSlip::free;  // mdbc
  ShiftingKind shifting = ShiftingKind::none;
  double shifting_coef = 2;      // A of the shift -A h |v| dt grad C
  double shifting_surface = 0.75;  // div r below this times D: the free surface, not shifted

  // The paper's scheme exactly: what every backend runs with its tuned passes.
  bool paper_scheme() const {
    return kernel == KernelKind::cubic && density == DensityKind::summation && diffusion == DiffusionKind::none &&
           viscosity == ViscosityKind::artificial && integrator == IntegratorKind::leapfrog &&
           time_step == TimeStepKind::monaghan && walls == WallKind::repulsive && shifting == ShiftingKind::none;
  }
};

}  // namespace gridsph
