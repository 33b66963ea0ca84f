#include "measure/gauges.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/fluid_totals.hpp"
#include "core/physics/kernel_list.hpp"

namespace gridsph {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The top limbs' units: 2^-20 of m c0^2 and of the domain's extent, so that a term's top limb
// stays far below its clamp (2^31) and the last limb resolves 2^-80 of them.
constexpr int kTopBelowScale = 20;
}  // namespace

GaugeContext make_gauge_context(const CaseConfig& cfg, const SolverSetup& setup) {
  GaugeContext g;
  g.dim = cfg.dim;
  for (int d = 0; d < 3; ++d) g.origin[d] = cfg.origin[d];
  g.h = setup.physics.h;
  g.dx = cfg.dx;
  g.mass = setup.physics.mass;
  const double* gr = setup.physics.gravity;
  g.g = std::sqrt(gr[0] * gr[0] + gr[1] * gr[1] + gr[2] * gr[2]);
  g.kernel = setup.physics.kernel;
  g.c0 = setup.physics.c0 > 0 ? setup.physics.c0 : 1.0;
  g.extent = cfg.dx > 0 ? cfg.dx : 1.0;
  for (int d = 0; d < cfg.dim; ++d)
    g.extent = std::max({g.extent, std::fabs(cfg.domain.min[size_t(d)]), std::fabs(cfg.domain.max[size_t(d)])});
  return g;
}

std::vector<std::string> gauge_columns(const GaugeSpec& spec, int dim) {
  std::vector<std::string> c = {"t", "T", "x_front", "Z", "h_column", "H"};
  for (const auto& p : spec.probes) c.push_back("p_" + p.name);
  c.insert(c.end(), {"E_kin", "x_com", "y_com"});
  if (dim == 3) c.push_back("z_com");
  return c;
}

MeasureQuery gauge_query(const GaugeSpec& spec, const GaugeContext& ctx) {
  if (ctx.dim < 1 || ctx.dim > 3) throw std::invalid_argument("gauge_query: dim must be 1, 2 or 3");
  if (!(ctx.h > 0)) throw std::invalid_argument("gauge_query: h must be > 0");
  MeasureQuery q;
  for (const auto& pr : spec.probes)
    for (int d = 0; d < 3; ++d) q.points.push_back(d < ctx.dim ? pr.position[size_t(d)] + ctx.origin[d] : 0.0);
  FluidTotals& t = q.totals;
  t.on = true;
  for (int d = 0; d < 3; ++d) t.origin[d] = ctx.origin[d];
  // The kernel's support: (2h)^2 = 4 h h for the cubic, as each kernel's make(h) gives it.
  t.support2 = with_kernel<3, double>(ctx.kernel, ctx.h, [](const auto& k) { return k.support2; });
  t.need = int(std::ceil(spec.front_min_neighbours));
  t.column_lo = spec.column_wall_x;
  t.column_hi = spec.column_wall_x + (spec.column_band > 0 ? spec.column_band : 2 * ctx.dx);
  t.mass = ctx.mass;
  t.energy_exp = std::ilogb(std::max(ctx.mass, 1e-300) * ctx.c0 * ctx.c0) - kTopBelowScale;
  t.position_exp = std::ilogb(ctx.extent) - kTopBelowScale;
  return q;
}

std::vector<double> gauge_row(double t, const MeasureSums& sums, const GaugeSpec& spec, const GaugeContext& ctx) {
  const int dim = ctx.dim;
  const MeasureQuery q = gauge_query(spec, ctx);
  if (sums.totals.size() != size_t(kTotalSums) || sums.totals_max.size() != size_t(kTotalMaxima) ||
      sums.points.size() != q.n_points() * kPointSums)
    throw std::invalid_argument("gauge_row: the sums do not answer the gauges' query");
  const double front = sums.totals_max[0], top = sums.totals_max[1];
  const bool any_front = front > -std::numeric_limits<double>::infinity();
  const bool any_column = top > -std::numeric_limits<double>::infinity();
  const double a = spec.a;
  const double h_column = any_column ? top + 0.5 * ctx.dx : 0.0;
  std::vector<double> row;
  row.push_back(t);
  row.push_back(a > 0 && ctx.g > 0 ? t * std::sqrt(2 * ctx.g / a) : kNaN);
  // The front is the water's edge: the particle centre plus half a spacing, so the initial
  // column reports Z = 1 exactly (as h_column reports 2a).
  const double x_front = front + 0.5 * ctx.dx;
  row.push_back(any_front ? x_front : kNaN);
  row.push_back(a > 0 && any_front ? x_front / a : kNaN);
  row.push_back(h_column);
  row.push_back(a > 0 ? h_column / (2 * a) : kNaN);
  for (size_t k = 0; k < spec.probes.size(); ++k) {
    const double den = sums.points[kPointSums * k], num = sums.points[kPointSums * k + 1];
    row.push_back(den > 0 ? num / den : kNaN);
  }
  const int64_t* s = sums.totals.data();
  row.push_back(join_exact(s, q.totals.energy_exp));
  const double n = double(s[4 * kTotalLimbs]);
  const int ncom = dim == 3 ? 3 : 2;
  for (int d = 0; d < ncom; ++d)
    row.push_back(n > 0 ? join_exact(s + kTotalLimbs * (1 + d), q.totals.position_exp) / n : kNaN);
  return row;
}

}  // namespace gridsph
