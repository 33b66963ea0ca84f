#pragma once
// The one interface the run loop sees. A Solver is one backend (cpu, cuda) x one precision
// policy x one dimension, made by make_solver() (run/make_solver.hpp); the loop drives it through
// the steps of the paper's Fig. 1 and never sees a policy type. Backends implement it through
// SolverBase (particles/solver_base.hpp).
#include <iosfwd>
#include <stdexcept>
#include <cstdint>
#include <string>
#include <vector>

#include "model/measure_query.hpp"
#include "model/snapshot.hpp"
#include "model/solver_setup.hpp"

namespace gridsph {

class ParticleExchange;   // particles/particle_exchange.hpp
class DeviceFrameSource;  // model/device_frames.hpp

// Wall-clock seconds spent in each phase since construction (or the last reset).
struct PhaseTimes {
  double search = 0;     // cell binning, sort and reorder
  double density = 0;    // summation density and EOS
  double forces = 0;     // momentum equation, boundary force, gravity, time-step bound
  double integrate = 0;  // leapfrog kicks and drift
  double total() const { return search + density + forces + integrate; }
};

// A fluid particle the solver removed from the simulation during a step, with its state then
// (absolute position, velocity, density).
struct LostParticle {
  enum Reason { kLeftDomain = 1, kDensityOutOfRange = 2 };
  uint32_t id = 0;
  Reason reason = kLeftDomain;
  double pos[3] = {0, 0, 0};
  double vel[3] = {0, 0, 0};
  double rho = 0;
};
const char* lost_reason_text(LostParticle::Reason r);

class Solver {
 public:
  virtual ~Solver() = default;

  virtual std::string backend() const = 0;
  virtual std::string precision() const = 0;
  virtual int dim() const = 0;
  virtual size_t n_fluid() const = 0;
  virtual size_t n_boundary() const = 0;

  // First part of a step, up to the force evaluation: neighbour search, density (6), EOS (14),
  // the half kick (1/2) with the previous step's dt and acceleration, momentum (7) and external
  // forces. Returns the largest stable dt (Courant factor applied). A fluid particle that left
  // the domain, or whose density left [rho_min, rho_max], is removed first (take_lost() tells
  // which); throws SolverError if a value is not finite.
  virtual double begin_step(double dt_prev) = 0;
  // The particles removed since the last call, ordered by id (the same on every backend).
  virtual std::vector<LostParticle> take_lost() = 0;
  // Second part: the half kick and the drift (2/2) with this step's dt.
  virtual void end_step(double dt) = 0;

  // Particles in double, absolute coordinates, fluid first then boundary, each set ordered by id
  // (removed particles are missing, so ids can have gaps).
  virtual void snapshot(Snapshot& out) const = 0;

  // The sums of a measurement (model/measure_query.hpp) at the state after begin_step, from the
  // backend's own arrays; out is resized to the query. Changes nothing of the run.
  virtual void measure(const MeasureQuery& q, MeasureSums& out) = 0;

  // Exact state (every stored array in its own type and the current particle order), so that a
  // restored solver continues bit for bit.
  virtual void save_state(std::ostream& out) const = 0;
  virtual void load_state(std::istream& in) = 0;

  // Decomposed runs: the exchange that brings this process its neighbours' particles
  // (particles/particle_exchange.hpp); a solver without one is a whole run.
  virtual void attach_exchange(ParticleExchange* exchange) = 0;
  // A decomposed run moved this process's block (dynamic load balancing): its new cells
  // (cell_lo, ncell, own_lo/own_hi) and the boundary particles in them. Fluid particles stay;
  // the next exchange sends those now outside to their owners.
  virtual void regrid(const SolverSetup& local) = 0;

  // A backend whose particles live on a GPU may hand the live view its frames on the device
  // (model/device_frames.hpp); null: frames go through snapshot(). Owned by the solver.
  virtual DeviceFrameSource* device_frames() { return nullptr; }

  virtual PhaseTimes times() const = 0;
  virtual void reset_times() = 0;
  // Bytes of particle storage per particle (fluid arrays, boundary arrays and cell tables spread
  // over all particles).
  virtual double bytes_per_particle() const = 0;
};

inline const char* lost_reason_text(LostParticle::Reason r) {
  return r == LostParticle::kDensityOutOfRange ? "density out of range" : "left the domain";
}

// Thrown when the simulation itself fails (instability), not for bad input.
struct SolverError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Thrown where a backend cannot run here (cuda without a CUDA build or without a device).
struct BackendUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace gridsph
