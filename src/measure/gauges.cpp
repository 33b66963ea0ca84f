#include "measure/gauges.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "core/physics/kernel_list.hpp"

namespace gridsph {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Fluid particles hashed by cell (cell size the kernel's support, 2h or 3h) into a power-of-two
// table, counting-sorted so each bucket is a contiguous range. A hash rather than a dense grid:
// one stray particle far away must not blow up the grid's extent. Cells sharing a bucket only add candidates, which
// the distance test rejects; each bucket is visited once per query, so nothing counts twice.
class CellHash {
 public:
  CellHash(const std::vector<double>& x, size_t n, int dim, double cell) : x_(x), dim_(dim), inv_(1.0 / cell) {
    size_t nb = 1;
    while (nb < 2 * n) nb <<= 1;
    mask_ = nb - 1;
    start_.assign(nb + 1, 0);
    std::vector<uint32_t> b(n);
    for (size_t i = 0; i < n; ++i) {
      int64_t c[3];
      cell_of(&x[3 * i], c);
      b[i] = bucket(c);
      ++start_[b[i] + 1];
    }
    for (size_t k = 0; k < nb; ++k) start_[k + 1] += start_[k];
    items_.resize(n);
    std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < n; ++i) items_[fill[b[i]]++] = uint32_t(i);
  }

  // Calls f(j, r2) for every hashed particle j in the 3^dim cells around point q, until f
  // returns false.
  template <class F>
  void for_each_near(const double* q, F&& f) const {
    int64_t c0[3];
    cell_of(q, c0);
    uint32_t seen[27];
    int n_seen = 0;
    const int r1 = dim_ > 1 ? 1 : 0, r2 = dim_ > 2 ? 1 : 0;
    for (int a = -1; a <= 1; ++a)
      for (int b = -r1; b <= r1; ++b)
        for (int c = -r2; c <= r2; ++c) {
          const int64_t cc[3] = {c0[0] + a, c0[1] + b, c0[2] + c};
          const uint32_t bk = bucket(cc);
          bool dup = false;
          for (int k = 0; k < n_seen; ++k) dup |= seen[k] == bk;
          if (dup) continue;
          seen[n_seen++] = bk;
          for (uint32_t k = start_[bk]; k < start_[bk + 1]; ++k) {
            const uint32_t j = items_[k];
            const double* p = &x_[3 * j];
            const double d0 = p[0] - q[0], d1 = p[1] - q[1], d2 = p[2] - q[2];
            if (!f(j, d0 * d0 + d1 * d1 + d2 * d2)) return;
          }
        }
  }

 private:
  void cell_of(const double* p, int64_t* c) const {
    for (int d = 0; d < 3; ++d) c[d] = d < dim_ ? int64_t(std::floor(p[d] * inv_)) : 0;
  }
  uint32_t bucket(const int64_t* c) const {
    uint64_t k = uint64_t(c[0]) * 0x9E3779B97F4A7C15ull ^ uint64_t(c[1]) * 0xC2B2AE3D27D4EB4Full ^
                 uint64_t(c[2]) * 0x165667B19E3779F9ull;
    k ^= k >> 29;
    return uint32_t(k & mask_);
  }

  const std::vector<double>& x_;
  int dim_;
  double inv_;
  uint64_t mask_ = 0;
  std::vector<uint32_t> start_, items_;
};

// The Shepard sums of a probe over the hashed fluid particles j < n_own within the support of
// kernel k (ghosts, hashed for the neighbour counts, belong to their owners' sums).
// The kernel is made here, as before there was a choice: with -march=native the compiler contracts
// these sums into FMAs depending on the code around k.w, and the paper's probes must stay
// bit-identical.
template <int D, template <int, class> class Kernel>
void probe_sums(const CellHash& grid, const Snapshot& s, const std::vector<size_t>& at, size_t n_own, const double* q,
                double h, double& num, double& den, double& any) {
  const auto k = Kernel<D, double>::make(h);
  grid.for_each_near(q, [&](uint32_t j, double r2) {
    if (j >= n_own || !(r2 < k.support2)) return true;
    any = 1;
    // V_j = m / rho_j; the common mass cancels in the ratio, so it is left out (and an unset
    // mass cannot turn the probe into NaN).
    const double vw = k.w(r2) / s.rho[at[j]];
    num += vw * s.p[at[j]];
    den += vw;
    return true;
  });
}

template <int D>
void probe_sums_of(KernelKind kernel, const CellHash& grid, const Snapshot& s, const std::vector<size_t>& at,
                   size_t n_own, const double* q, double h, double& num, double& den, double& any) {
  switch (kernel) {
#define GRIDSPH_PROBE_SUMS(key, Type) \
  case KernelKind::key: return probe_sums<D, Type>(grid, s, at, n_own, q, h, num, den, any);
    GRIDSPH_FOR_EACH_KERNEL(GRIDSPH_PROBE_SUMS)
#undef GRIDSPH_PROBE_SUMS
  }
}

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
  return g;
}

std::vector<std::string> gauge_columns(const GaugeSpec& spec, int dim) {
  std::vector<std::string> c = {"t", "T", "x_front", "Z", "h_column", "H"};
  for (const auto& p : spec.probes) c.push_back("p_" + p.name);
  c.insert(c.end(), {"E_kin", "x_com", "y_com"});
  if (dim == 3) c.push_back("z_com");
  return c;
}

// Layout of a partial: x_front, any_front, top, any_column, ekin, com x, y, z, n, then per probe
// num, den, any.
namespace {
constexpr size_t kFixed = 9;
}

std::vector<RunGroup::Op> gauge_partial_ops(const GaugeSpec& spec) {
  using Op = RunGroup::Op;
  std::vector<Op> ops = {Op::max, Op::max, Op::max, Op::max, Op::sum, Op::sum, Op::sum, Op::sum, Op::sum};
  for (size_t k = 0; k < spec.probes.size(); ++k) ops.insert(ops.end(), {Op::sum, Op::sum, Op::max});
  return ops;
}

std::vector<double> gauge_partial(const Snapshot& s, const GaugeSpec& spec, const GaugeContext& ctx) {
  const int dim = ctx.dim;
  if (dim < 1 || dim > 3) throw std::invalid_argument("measure_gauges: dim must be 1, 2 or 3");
  if (!(ctx.h > 0)) throw std::invalid_argument("measure_gauges: h must be > 0");
  const size_t nf = s.n_fluid, ng = s.n_ghost, first_ghost = s.n_fluid + s.n_boundary;
  if (s.pos.size() < 3 * (first_ghost + ng) || s.vel.size() < 3 * nf || s.rho.size() < first_ghost + ng ||
      s.p.size() < first_ghost + ng)
    throw std::invalid_argument("measure_gauges: snapshot arrays shorter than its particle counts");
  const int up = dim - 1;  // vertical axis

  // Case-frame fluid positions, own particles first, then the ghosts; unused axes stay 0.
  const size_t n = nf + ng;
  std::vector<size_t> at(n);
  for (size_t i = 0; i < nf; ++i) at[i] = i;
  for (size_t i = 0; i < ng; ++i) at[nf + i] = first_ghost + i;
  std::vector<double> x(3 * n, 0.0);
  for (size_t i = 0; i < n; ++i)
    for (int d = 0; d < dim; ++d) x[3 * i + d] = s.pos[3 * at[i] + d] - ctx.origin[d];

  // The kernel's support: (2h)^2 = 4 h h for the cubic, as each kernel's make(h) gives it.
  const double support_factor = kernel_support_factor(ctx.kernel);
  const double support2 = with_kernel<3, double>(ctx.kernel, ctx.h, [](const auto& k) { return k.support2; });
  const CellHash grid(x, n, dim, support_factor * ctx.h);

  // Non-stray: at least front_min_neighbours fluid neighbours within the support (self
  // excluded), ghosts counted. Only the threshold matters, so each search stops as soon as it is reached.
  const double need = std::ceil(spec.front_min_neighbours);
  std::vector<uint8_t> non_stray(nf, 0);
#pragma omp parallel for schedule(dynamic, 4096)
  for (long long i = 0; i < (long long)nf; ++i) {
    double c = 0;
    if (c < need)
      grid.for_each_near(&x[3 * i], [&](uint32_t j, double r2) {
        c += (j != uint32_t(i) && r2 < support2);
        return c < need;
      });
    non_stray[i] = c >= need;
  }

  const double band = spec.column_band > 0 ? spec.column_band : 2 * ctx.dx;
  double x_front = -std::numeric_limits<double>::infinity();
  double top = -std::numeric_limits<double>::infinity();
  double ekin = 0, com[3] = {0, 0, 0};
  bool any_front = false, any_column = false;
  for (size_t i = 0; i < nf; ++i) {
    const double* xi = &x[3 * i];
    const double* v = &s.vel[3 * i];
    ekin += 0.5 * ctx.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int d = 0; d < 3; ++d) com[d] += xi[d];
    if (!non_stray[i]) continue;  // stray: droplet or splash
    if (xi[0] > x_front) x_front = xi[0];
    any_front = true;
    if (xi[0] >= spec.column_wall_x && xi[0] <= spec.column_wall_x + band) {
      if (xi[up] > top) top = xi[up];
      any_column = true;
    }
  }
  std::vector<double> part = {x_front, any_front ? 1.0 : 0.0, top, any_column ? 1.0 : 0.0, ekin,
                              com[0], com[1], com[2], double(nf)};
  for (const auto& pr : spec.probes) {
    const double q[3] = {pr.position[0], dim > 1 ? pr.position[1] : 0.0, dim > 2 ? pr.position[2] : 0.0};
    double num = 0, den = 0, any = 0;
    if (dim == 1) probe_sums_of<1>(ctx.kernel, grid, s, at, nf, q, ctx.h, num, den, any);
    if (dim == 2) probe_sums_of<2>(ctx.kernel, grid, s, at, nf, q, ctx.h, num, den, any);
    if (dim == 3) probe_sums_of<3>(ctx.kernel, grid, s, at, nf, q, ctx.h, num, den, any);
    part.insert(part.end(), {num, den, any});
  }
  return part;
}

std::vector<double> gauge_row(double t, const std::vector<double>& part, const GaugeSpec& spec,
                              const GaugeContext& ctx) {
  const int dim = ctx.dim;
  const bool any_front = part[1] > 0, any_column = part[3] > 0;
  const double a = spec.a;
  const double h_column = any_column ? part[2] + 0.5 * ctx.dx : 0.0;
  const double nf = part[8];
  std::vector<double> row;
  row.push_back(t);
  row.push_back(a > 0 && ctx.g > 0 ? t * std::sqrt(2 * ctx.g / a) : kNaN);
  // The front is the water's edge: the particle centre plus half a spacing, so the initial
  // column reports Z = 1 exactly (as h_column reports 2a).
  const double x_front = part[0] + 0.5 * ctx.dx;
  row.push_back(any_front ? x_front : kNaN);
  row.push_back(a > 0 && any_front ? x_front / a : kNaN);
  row.push_back(h_column);
  row.push_back(a > 0 ? h_column / (2 * a) : kNaN);
  for (size_t k = 0; k < spec.probes.size(); ++k) {
    const double num = part[kFixed + 3 * k], den = part[kFixed + 3 * k + 1], any = part[kFixed + 3 * k + 2];
    row.push_back(any > 0 && den > 0 ? num / den : kNaN);
  }
  row.push_back(part[4]);
  const int ncom = dim == 3 ? 3 : 2;
  for (int d = 0; d < ncom; ++d) row.push_back(nf > 0 ? part[5 + size_t(d)] / nf : kNaN);
  return row;
}

std::vector<double> measure_gauges(const Snapshot& s, const GaugeSpec& spec, const GaugeContext& ctx) {
  return gauge_row(s.t, gauge_partial(s, spec, ctx), spec, ctx);
}
}  // namespace gridsph
