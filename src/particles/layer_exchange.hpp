#pragma once
// The exchange of one process's block of cells with its neighbours (particles/particle_exchange.hpp),
// whatever carries the messages: in stages, one per axis with neighbours, each with the neighbour
// below and the one above (a corner's particles travel through the edge neighbour, forwarded in
// the next axis' stage):
//   - migration: the own particles whose cell left the block go to the neighbour on that side (a
//     particle moves less than one cell in a step, so it is at most one block away per axis);
//   - ghosts: the layers of cells next to each neighbour (halo[axis] of them, one message each)
//     are sent to it with what the density pass reads (positions, ids), received ghosts
//     included, so corners arrive;
//   - after the density pass the same particles' density and velocity follow;
//   - within the force pass, a scheme's derived values of them (Antuono's density gradient);
//   - dynamic walls (dbc, mdbc): the wall particles of the layer next to each neighbour, whose
//     state the owner computed from fluid the neighbour does not hold, overwrite the neighbour's
//     copies in its first halo layer (the only walls its fluid reaches), through the same stages.
// On a periodic axis the blocks at the two ends are neighbours across the wrap (a block that spans
// the axis is its own neighbour there): what crosses it is moved by the period on arrival
// (HaloStore::shift), so a ghost is the periodic image and a migrating particle re-enters at the
// other end with its id. The transport is the subclass's: MPI (mpi/halo_exchange.hpp), or the
// process itself for a single process with periodic axes (particles/periodic_exchange.hpp).
#include <chrono>
#include <vector>

#include "particles/halo_store.hpp"
#include "particles/particle_exchange.hpp"

namespace gridsph {

// One block as the exchange sees it.
struct ExchangeBlock {
  int dim = 1;
  int own_lo[3] = {0, 0, 0}, own_hi[3] = {0, 0, 0};  // owned cells, inclusive, global indices
  int lower[3] = {-1, -1, -1}, upper[3] = {-1, -1, -1};  // the neighbour below / above per axis, -1: none
  int period[3] = {0, 0, 0};  // cells of the whole domain along a periodic axis, 0: not periodic
  int halo[3] = {1, 1, 1};    // halo layers per axis (mpi/decomposition.hpp)
};

class LayerExchange : public ParticleExchange {
 public:
  void exchange_particles(HaloStore& s) override;
  void after_sort(HaloStore& s) override;
  void refresh_ghosts(HaloStore& s) override;
  void refresh_derived(HaloStore& s) override;
  void refresh_walls(HaloStore& s) override;

  ExchangeTotals totals() const override { return stats_; }
  const ExchangeTotals& stats() const { return stats_; }
  void reset_stats() { stats_ = ExchangeTotals{}; }

 protected:
  explicit LayerExchange(const ExchangeBlock& b) : b_(b) {}
  void set_block(const ExchangeBlock& b) { b_ = b; }
  int neighbour_below(int axis) const { return b_.lower[axis]; }
  int neighbour_above(int axis) const { return b_.upper[axis]; }
  // Sends to_lower to the neighbour below and to_upper to the one above on `axis` (nothing where
  // there is none) and receives what they send this way (empty where there is none). `kind` tells
  // the messages of one step apart: 0 migration, 1 ghosts, 2 refresh, 3 derived values, 4 walls.
  virtual void swap(int axis, int kind, const PackedParticles& to_lower, const PackedParticles& to_upper,
                    PackedParticles& from_lower, PackedParticles& from_upper) = 0;
  using Clock = std::chrono::steady_clock;
  ExchangeTotals stats_;

 private:
  bool has_neighbours(int a) const { return b_.lower[a] >= 0 || b_.upper[a] >= 0; }
  // Every axis' ghost layers once more: pack(sent selection, out) to each neighbour, unpack(received
  // selection, in) from each; `kind` as swap's, `what` ends the error of a count that differs.
  template <class Pack, class Unpack>
  void refresh_layers(int kind, const char* what, Pack&& pack, Unpack&& unpack);
  // Particles that came across the wrap of a periodic axis, moved to this end's side of it.
  void across_wrap(HaloStore& s, int axis, PackedParticles& from_lower, PackedParticles& from_upper) const;

  ExchangeBlock b_;
  // per axis and halo layer (0: next to the neighbour): the ghosts sent down and up, and the
  // slots of those received from below and above
  std::vector<ParticleSelection> sent_lo_[3], sent_hi_[3], recv_lo_[3], recv_hi_[3];
};

}  // namespace gridsph
