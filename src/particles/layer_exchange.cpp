#include "particles/layer_exchange.hpp"

#include <stdexcept>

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
  // Ghosts, axis by axis: the layer next to each neighbour, ghosts of earlier axes included.
  for (int a = 0; a < b_.dim; ++a) {
    sent_lo_[a].index.clear();
    sent_hi_[a].index.clear();
    recv_lo_[a].index.clear();
    recv_hi_[a].index.clear();
    if (!has_neighbours(a)) continue;
    PackedParticles down, up, from_lower, from_upper;
    if (b_.lower[a] >= 0) s.pack_layer(a, b_.own_lo[a], kHalo, down, sent_lo_[a]);
    if (b_.upper[a] >= 0) s.pack_layer(a, b_.own_hi[a], kHalo, up, sent_hi_[a]);
    swap(a, 1, down, up, from_lower, from_upper);
    across_wrap(s, a, from_lower, from_upper);
    s.append(from_lower, true, &recv_lo_[a]);
    s.append(from_upper, true, &recv_hi_[a]);
    stats_.ghosts += (long long)(from_lower.count + from_upper.count);
  }
  stats_.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
}

void LayerExchange::after_sort(HaloStore& s) {
  for (int a = 0; a < b_.dim; ++a)
    for (ParticleSelection* sel : {&sent_lo_[a], &sent_hi_[a], &recv_lo_[a], &recv_hi_[a]}) s.remap(*sel);
}

void LayerExchange::refresh_ghosts(HaloStore& s) {
  const auto t0 = Clock::now();
  for (int a = 0; a < b_.dim; ++a) {
    if (!has_neighbours(a)) continue;
    PackedParticles down, up, from_lower, from_upper;
    if (b_.lower[a] >= 0) s.pack(sent_lo_[a], kRefresh, down);
    if (b_.upper[a] >= 0) s.pack(sent_hi_[a], kRefresh, up);
    swap(a, 2, down, up, from_lower, from_upper);
    if (from_lower.count != recv_lo_[a].index.size() || from_upper.count != recv_hi_[a].index.size())
      throw std::runtime_error("halo exchange: a neighbour refreshed another number of ghosts than it sent");
    s.unpack(recv_lo_[a], from_lower);
    s.unpack(recv_hi_[a], from_upper);
  }
  s.ghosts_refreshed();
  stats_.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
}

void LayerExchange::refresh_derived(HaloStore& s) {
  const auto t0 = Clock::now();
  for (int a = 0; a < b_.dim; ++a) {
    if (!has_neighbours(a)) continue;
    PackedParticles down, up, from_lower, from_upper;
    if (b_.lower[a] >= 0) s.pack_derived(sent_lo_[a], down);
    if (b_.upper[a] >= 0) s.pack_derived(sent_hi_[a], up);
    swap(a, 3, down, up, from_lower, from_upper);
    if (from_lower.count != recv_lo_[a].index.size() || from_upper.count != recv_hi_[a].index.size())
      throw std::runtime_error("halo exchange: a neighbour sent derived values of another number of ghosts");
    s.unpack_derived(recv_lo_[a], from_lower);
    s.unpack_derived(recv_hi_[a], from_upper);
  }
  stats_.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace gridsph
