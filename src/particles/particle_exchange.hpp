#pragma once
// The exchange of a decomposed run as the solver sees it: three calls per step, made by
// SolverBase at the points of Fig. 1 where a process needs its neighbours' particles. A single
// process has none (SolverBase then calls nothing). Implemented by src/mpi.
#include "particles/halo_store.hpp"

namespace gridsph {

// What the force pass reports back to the step.
struct ForceSummary {
  double dt_min = 1e300;  // smallest per-particle time-step bound (before the Courant factor)
  int non_finite = 0;     // particles with a non-finite density, acceleration or bound
};

// Counters of one process's exchange since it was made: bench takes their differences around
// the steps it times, so a caller needs no knowledge of the implementation behind it.
struct ExchangeTotals {
  long long steps = 0, migrated = 0, ghosts = 0, bytes_sent = 0;
  double seconds = 0;  // wall time in the exchange's calls, waiting for neighbours included
};

class ParticleExchange {
 public:
  virtual ~ParticleExchange() = default;
  virtual ExchangeTotals totals() const = 0;
  // Before the sort: particles that left this process's block go to their new owners; the
  // ghosts of the last step are dropped and this step's arrive (positions and ids).
  virtual void exchange_particles(HaloStore& s) = 0;
  // After the sort: the selections of exchange_particles follow the particles.
  virtual void after_sort(HaloStore& s) = 0;
  // After the density pass and the first half kick: the ghosts' density and velocity.
  virtual void refresh_ghosts(HaloStore& s) = 0;
  // Within the force pass: the ghosts' derived values (HaloStore::pack_derived), where the
  // scheme has any.
  virtual void refresh_derived(HaloStore& s) = 0;
  // After the dynamic walls' pass (dbc, mdbc): the walls next to a neighbour take the state
  // their owner computed (HaloStore::pack_walls).
  virtual void refresh_walls(HaloStore& s) = 0;
  // The step's smallest time-step bound and non-finite count over all processes.
  virtual void reduce(ForceSummary& s) = 0;
};

}  // namespace gridsph
