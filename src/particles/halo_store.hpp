#pragma once
// What the exchange layer of a decomposed run (src/mpi) asks of a backend's particle arrays, in
// the backend's own storage: host arrays for the CPU, device arrays for CUDA, where selecting and
// packing run on the device and only the packed particles cross to the host. The exchange layer
// decides which layers go to which neighbour; the store selects, packs, removes and appends.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace gridsph {

// Particles in transit: for `count` particles, the fields with any of `flags`, in the field
// list's order, component by component, each component as `count` contiguous values.
struct PackedParticles {
  unsigned flags = 0;
  size_t count = 0;
  std::vector<unsigned char> bytes;
};

// Particles of this process remembered between the calls of one step (the ghosts it sent to a
// neighbour, the slots of the ghosts it received): indices into the backend's arrays.
struct ParticleSelection {
  std::vector<int32_t> index;
};

class HaloStore {
 public:
  virtual ~HaloStore() = default;
  // Removes the ghosts of the last step, and the particles to remove (they left the domain or
  // their density left its range: recorded as lost, as a single process would). What is left
  // are this process's own particles.
  virtual void drop_ghosts_and_lost() = 0;
  // Removes the particles whose cell on `axis` lies below `lo` or above `hi` and returns them
  // with every field of their state (kSaved), below and above.
  virtual void take_outside(int axis, int lo, int hi, PackedParticles& below, PackedParticles& above) = 0;
  // Appends particles as this process's own (ghost = false) or as ghosts; `slots`, when given,
  // receives their indices.
  virtual void append(const PackedParticles& p, bool ghost, ParticleSelection* slots) = 0;
  // The particles, own or ghost, whose cell on `axis` is `layer`: packed with the fields of
  // `flags`, and remembered in `sel`.
  virtual void pack_layer(int axis, int layer, unsigned flags, PackedParticles& out, ParticleSelection& sel) = 0;
  // The selected particles' current values of the fields of `flags` (packed), and the reverse.
  virtual void pack(const ParticleSelection& sel, unsigned flags, PackedParticles& out) = 0;
  virtual void unpack(const ParticleSelection& sel, const PackedParticles& in) = 0;
  // After the sort: a selection made before it, mapped to its particles' new places.
  virtual void remap(ParticleSelection& sel) const = 0;
  // Particles that crossed the wrap of a periodic axis (packed with their positions): moved by
  // `cells` cells on `axis` (the period, up or down), exactly as the policy moves an image
  // (P::shift).
  virtual void shift(PackedParticles& p, int axis, int cells) const = 0;
  // After unpack of the refreshed fields: recompute what the force pass derives from them.
  virtual void ghosts_refreshed() = 0;
  // Values a scheme derives per particle from its neighbours within the force pass (Antuono's
  // density gradient), which a ghost must take from its owner: the selected particles' values
  // packed, and the reverse. None by default.
  virtual void pack_derived(const ParticleSelection& sel, PackedParticles& out) {
    out.flags = 0;
    out.count = sel.index.size();
    out.bytes.clear();
  }
  virtual void unpack_derived(const ParticleSelection&, const PackedParticles&) {}
  // Dynamic walls (dbc, mdbc) carry a state each process computes for its copies of them: the
  // wall particles whose cell on `axis` is `layer`, ordered by their cells and ids (so the same
  // walls, held by two processes, come in the same order on both), their state packed with their
  // ids, and the reverse, which checks the ids. Both backends implement them (SolverBase
  // selects; the default throws for a store that holds no walls' state).
  virtual void select_walls(int, int, ParticleSelection&) const { no_wall_state(); }
  virtual void pack_walls(const ParticleSelection&, PackedParticles&) const { no_wall_state(); }
  virtual void unpack_walls(const ParticleSelection&, const PackedParticles&) { no_wall_state(); }

 private:
  [[noreturn]] static void no_wall_state() {
    throw std::logic_error("halo exchange: this backend does not exchange the walls' state");
  }
};

}  // namespace gridsph
