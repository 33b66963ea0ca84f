#pragma once
// The bin of a fluid particle in the sort by cell, on every backend: its linear search cell, or
// `ncells` (the bin sorted last, whose particles the solver removes) when it left the domain or
// its density left [rho_min, rho_max] (DualSPHysics' RhopOut). The density is the last density
// pass's; NaN stays in the run, so that the force pass reports it as non-finite.
#include <cstdint>

#include "grid_frame.hpp"
#include "hd.hpp"
#include "particle_view.hpp"

namespace gridsph {

template <class P, int D>
GRIDSPH_HD int32_t bin_of(const FluidView<P, D>& f, int i, const GridFrame<D>& g, typename P::Real rho_min,
                          typename P::Real rho_max, int32_t ncells) {
  const auto c = P::cell_of(P::template load<D>(f.x, f.cell, i), g);
  if (!g.inside(c)) return ncells;
  const typename P::Real rho = f.rho[i];
  return rho < rho_min || rho > rho_max ? ncells : g.linear(c);
}

}  // namespace gridsph
