#pragma once
// A single process with periodic axes: its block spans the whole domain, so on a periodic axis it
// is its own neighbour across the wrap. What it sends down comes back to it from above, and the
// reverse; LayerExchange moves both by the period. So the images of a periodic axis are the same
// ghosts a decomposed run makes, through the same code, and a run is bit-identical whether an axis
// is split among processes or not. SolverBase makes one when its frame has a periodic axis and
// no exchange was attached.
#include <utility>

#include "particles/layer_exchange.hpp"

namespace gridsph {

class PeriodicExchange final : public LayerExchange {
 public:
  // own_lo/own_hi: the domain's cells; period: the periodic axes' cell counts (0 elsewhere).
  PeriodicExchange(int dim, const int own_lo[3], const int own_hi[3], const int period[3])
      : LayerExchange(block(dim, own_lo, own_hi, period)) {}
  void reduce(ForceSummary&) override {}  // one process: its summary is the run's

 protected:
  void swap(int, int, const PackedParticles& to_lower, const PackedParticles& to_upper, PackedParticles& from_lower,
            PackedParticles& from_upper) override {
    from_upper = to_lower;
    from_lower = to_upper;
  }

 private:
  static ExchangeBlock block(int dim, const int own_lo[3], const int own_hi[3], const int period[3]) {
    ExchangeBlock b;
    b.dim = dim;
    for (int a = 0; a < 3; ++a) {
      b.own_lo[a] = own_lo[a];
      b.own_hi[a] = own_hi[a];
      b.period[a] = a < dim ? period[a] : 0;
      b.lower[a] = b.upper[a] = b.period[a] ? 0 : -1;  // itself, across the wrap
    }
    return b;
  }
};

}  // namespace gridsph
