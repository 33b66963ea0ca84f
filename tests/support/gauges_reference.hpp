#pragma once
// The dam-break gauges of a snapshot, computed on the host in double with a cell hash of their
// own: the reference the solver's gauges (measure/gauges.hpp) are tested against. The columns are
// gauge_columns(spec, ctx.dim)'s.
#include <vector>

#include "measure/gauges.hpp"
#include "model/snapshot.hpp"

namespace gridsph::testing {

std::vector<double> reference_gauges(const Snapshot& s, const GaugeSpec& spec, const GaugeContext& ctx);

}  // namespace gridsph::testing
