#pragma once
// The physics axis' run-time choices (the case file's [scheme] table, docs/physics.md): one enum
// per component and the names the case file uses. The kernels' list is core/physics/kernel_list.hpp.
#include "core/physics/kernel_list.hpp"

namespace gridsph {

// How the density is found: the paper's summation (6), or integrated from the continuity
// equation drho_i/dt = sum_j m v_ij . grad_i W_ij (then a state variable, sorted and saved).
enum class DensityKind : int { summation, continuity };
// A density-diffusion term added to the continuity equation (continuity only):
// none; Molteni & Colagrossi (2009); Fourtakas et al. (2019), whose hydrostatic part is removed;
// Antuono et al. (2010)'s delta-SPH, whose density difference is corrected by the renormalised
// density gradients of both particles (an extra pass: core/physics/density_gradient.hpp).
enum class DiffusionKind : int { none, molteni, fourtakas, antuono };
// Monaghan's artificial viscosity (8)-(13), or the laminar viscosity of Morris et al. (1997).
enum class ViscosityKind : int { artificial, laminar };
// The paper's kick-drift-kick leapfrog (Fig. 1), the symplectic position-Verlet predictor-
// corrector of DualSPHysics (two force passes per step), or Verlet with an Euler step every N.
enum class IntegratorKind : int { leapfrog, symplectic, verlet };
// The time-step bound: Monaghan (1992), as the paper; or DualSPHysics' force and viscous bounds.
enum class TimeStepKind : int { monaghan, dualsphysics };
// The wall model: the paper's fixed boundary particles, which mirror the fluid particle next to
// them and repel it (Lennard-Jones); or dynamic boundary particles (DBC, Crespo et al. 2007, as
// DualSPHysics): fixed particles with a density of their own from the continuity equation over
// their fluid neighbours (never below rho0), and its pressure from the equation of state; or
// modified DBC (mDBC, English et al. 2022): the density extrapolated from a ghost node mirrored
// into the fluid along the wall particle's normal, by a first-order consistent interpolation.
enum class WallKind : int { repulsive, dbc, mdbc };
// mDBC's wall velocity: the ghost node's, mirrored (free slip: tangential kept, normal reversed),
// or reversed (no slip: zero at the wall face).
enum class WallSlip : int { free, no_slip };
// Particle shifting after each step's drift: none, or Lind et al. (2012)'s Fickian shift down the
// particle concentration's gradient (core/physics/shifting.hpp).
enum class ShiftingKind : int { none, fickian };

}  // namespace gridsph
