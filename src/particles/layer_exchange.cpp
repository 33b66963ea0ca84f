#include "particles/layer_exchange.hpp"

#include <stdexcept>
#include <string>

#include "core/particle_fields.hpp"

namespace gridsph {

void LayerExchange::across_wrap(HaloStore& s, int a, PackedParticles& from_lower, PackedParticles& from_upper) const {
  if (!b_.period[a]) return;
  // The block at the bottom hears from below what left the top (cells period - 1, period), and
  // the block at the top hears from above what left the bottom (cells -1, 0).
  if (b_.own_lo[a] == 0 && from_lower.count) s.shift(from_lower, a, -b_.period[a]);
  if (b_.own_hi[a] == b_.period[a] - 1 && from_upper.count) s.shift(from_upper, a, b_.period[a]);
}

void LayerExchange::exchange_particles(HaloStore& s) {
  const auto t0 = Clock::now();
  ++stats_.steps;
  s.drop_ghosts_and_lost();
  // Migration, axis by axis: what left the block below or above goes to that neighbour.
  for (int a = 0; a < b_.dim; ++a) {
    if (!has_neighbours(a)) continue;
    PackedParticles below, above, from_lower, from_upper;
    s.take_outside(a, b_.own_lo[a], b_.own_hi[a], below, above);
    if ((below.count && b_.lower[a] < 0) || (above.count && b_.upper[a] < 0))
      throw std::runtime_error("halo exchange: a particle outside the domain was not removed");
    stats_.migrated += (long long)(below.count + above.count);
    swap(a, 0, below, above, from_lower, from_upper);
    across_wrap(s, a, from_lower, from_upper);
    s.append(from_lower, false, nullptr);
    s.append(from_upper, false, nullptr);
  }
  // Ghosts, axis by axis: the layers next to each neighbour, ghosts of earlier axes included; one
  // message per layer (a block is at least halo cells wide, so the layers are its own).
  for (int a = 0; a < b_.dim; ++a) {
    for (auto* sel : {&sent_lo_[a], &sent_hi_[a], &recv_lo_[a], &recv_hi_[a]}) sel->assign(size_t(b_.halo[a]), {});
    if (!has_neighbours(a)) continue;
    for (int k = 0; k < b_.halo[a]; ++k) {
      PackedParticles down, up, from_lower, from_upper;
      if (b_.lower[a] >= 0) s.pack_layer(a, b_.own_lo[a] + k, kHalo, down, sent_lo_[a][size_t(k)]);
      if (b_.upper[a] >= 0) s.pack_layer(a, b_.own_hi[a] - k, kHalo, up, sent_hi_[a][size_t(k)]);
      swap(a, 1, down, up, from_lower, from_upper);
      across_wrap(s, a, from_lower, from_upper);
      s.append(from_lower, true, &recv_lo_[a][size_t(k)]);
      s.append(from_upper, true, &recv_hi_[a][size_t(k)]);
      stats_.ghosts += (long long)(from_lower.count + from_upper.count);
    }
  }
  stats_.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
}

void LayerExchange::after_sort(HaloStore& s) {
  for (int a = 0; a < b_.dim; ++a)
    for (auto* sels : {&sent_lo_[a], &sent_hi_[a], &recv_lo_[a], &recv_hi_[a]})
      for (ParticleSelection& sel : *sels) s.remap(sel);
}

// The ghosts' layers again, the particles of each as sent when they were made: what pack(sel,
// out) writes of a sent layer goes to the neighbour, and unpack(sel, in) writes what arrives into
// the received layer's slots (the ghosts' refresh and the derived values are this loop with
// another pair).
template <class Pack, class Unpack>
void LayerExchange::refresh_layers(int kind, const char* what, Pack&& pack, Unpack&& unpack) {
  for (int a = 0; a < b_.dim; ++a) {
    if (!has_neighbours(a)) continue;
    for (size_t k = 0; k < sent_lo_[a].size(); ++k) {
      PackedParticles down, up, from_lower, from_upper;
      if (b_.lower[a] >= 0) pack(sent_lo_[a][k], down);
      if (b_.upper[a] >= 0) pack(sent_hi_[a][k], up);
      swap(a, kind, down, up, from_lower, from_upper);
      if (from_lower.count != recv_lo_[a][k].index.size() || from_upper.count != recv_hi_[a][k].index.size())
        throw std::runtime_error(std::string("halo exchange: a neighbour ") + what);
      unpack(recv_lo_[a][k], from_lower);
      unpack(recv_hi_[a][k], from_upper);
    }
  }
}

void LayerExchange::refresh_ghosts(HaloStore& s) {
  const auto t0 = Clock::now();
  refresh_layers(
      2, "refreshed another number of ghosts than it sent",
      [&](const ParticleSelection& sel, PackedParticles& out) { s.pack(sel, kRefresh, out); },
      [&](const ParticleSelection& sel, const PackedParticles& in) { s.unpack(sel, in); });
  s.ghosts_refreshed();
  stats_.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
}

void LayerExchange::refresh_derived(HaloStore& s) {
  const auto t0 = Clock::now();
  refresh_layers(
      3, "sent derived values of another number of ghosts",
      [&](const ParticleSelection& sel, PackedParticles& out) { s.pack_derived(sel, out); },
      [&](const ParticleSelection& sel, const PackedParticles& in) { s.unpack_derived(sel, in); });
  stats_.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
}

void LayerExchange::refresh_walls(HaloStore& s) {
  const auto t0 = Clock::now();
  for (int a = 0; a < b_.dim; ++a) {
    if (!has_neighbours(a)) continue;
    // Walls are not exchanged, every block holds its held cells' own copies: the same walls on
    // both sides of a cut, in the same order (HaloStore::select_walls), so only values travel.
    PackedParticles down, up, from_lower, from_upper;
    ParticleSelection sel, into_lo, into_hi;
    if (b_.lower[a] >= 0) {
      s.select_walls(a, b_.own_lo[a], sel);
      s.pack_walls(sel, down);
      s.select_walls(a, b_.own_lo[a] - 1, into_lo);
    }
    if (b_.upper[a] >= 0) {
      s.select_walls(a, b_.own_hi[a], sel);
      s.pack_walls(sel, up);
      s.select_walls(a, b_.own_hi[a] + 1, into_hi);
    }
    swap(a, 4, down, up, from_lower, from_upper);
    if (b_.lower[a] >= 0) s.unpack_walls(into_lo, from_lower);
    if (b_.upper[a] >= 0) s.unpack_walls(into_hi, from_upper);
  }
  stats_.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace gridsph
