#pragma once
// Lattice arithmetic shared by the reader (which must size a case before anything is generated)
// and the particle builder (which generates it), so both count particles the same way.
#include <cstddef>

#include "model/case_config.hpp"

namespace gridsph {

// Number of lattice points lo + (i + 0.5) dx, i = 0, 1, ..., that are < hi (0 if none).
// Exact for the floating-point comparison the builder makes; returned as double so that an
// absurd case (dx far too small) cannot overflow before it is rejected.
double lattice_count(double lo, double hi, double dx);
// The same for i = first, first + 1, ... (the tank's lattice starts L layers below its inner box).
double lattice_count(double lo, int first, double hi, double dx);

// Boundary layers of a tank: its `layers`, or ceil(support/dx) when 0, the support being the
// scheme's kernel's (2h, or 3h for the quintic): enough to fill the kernel support of a fluid
// particle at the wall.
int tank_layers(const CaseConfig& c);
// ceil(support/dx): the layers a wall needs to fill the kernel support (a [[geometry]] wall's
// default).
int support_layers(const CaseConfig& c);

// Particles the case will have, from box volumes / dx^dim, before any is generated (fluid
// overlaps and removals near walls not subtracted, so it is an upper estimate).
double estimate_particle_count(const CaseConfig& c);

// Bytes of physical memory available now (sysconf _SC_AVPHYS_PAGES * _SC_PAGESIZE).
double available_memory_bytes();

// Memory per particle used for the "too large" check and the summary's estimate.
constexpr double kBytesPerParticle = 400;

}  // namespace gridsph
