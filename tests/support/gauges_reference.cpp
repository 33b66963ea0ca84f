// The dam-break gauges computed the way gauges.csv was before the solver measured them: on the
// host, from a snapshot in double, with a hashed cell grid of its own. The backend's gauges
// (measure/gauges.hpp, core/fluid_totals.hpp) are tested against it, and it against closed forms.
#include "support/gauges_reference.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "core/physics/kernel_list.hpp"

namespace gridsph::testing {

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

// The Shepard sums of a probe over the hashed fluid particles within the support of kernel k.
template <int D, template <int, class> class Kernel>
void probe_sums(const CellHash& grid, const Snapshot& s, const double* q,
                double h, double& num, double& den, double& any) {
  const auto k = Kernel<D, double>::make(h);
  grid.for_each_near(q, [&](uint32_t j, double r2) {
    if (!(r2 < k.support2)) return true;
    any = 1;
    const double vw = k.w(r2) / s.rho[j];
    num += vw * s.p[j];
    den += vw;
    return true;
  });
}

template <int D>
void probe_sums_of(KernelKind kernel, const CellHash& grid, const Snapshot& s, const double* q, double h, double& num, double& den, double& any) {
  switch (kernel) {
#define GRIDSPH_PROBE_SUMS(key, Type) \
  case KernelKind::key: return probe_sums<D, Type>(grid, s, q, h, num, den, any);
    GRIDSPH_FOR_EACH_KERNEL(GRIDSPH_PROBE_SUMS)
#undef GRIDSPH_PROBE_SUMS
  }
}

}  // namespace

std::vector<double> reference_gauges(const Snapshot& s, const GaugeSpec& spec, const GaugeContext& ctx) {
  const int dim = ctx.dim;
  if (dim < 1 || dim > 3) throw std::invalid_argument("reference_gauges: dim must be 1, 2 or 3");
  if (!(ctx.h > 0)) throw std::invalid_argument("reference_gauges: h must be > 0");
  const size_t nf = s.n_fluid;
  if (s.pos.size() < 3 * s.size() || s.vel.size() < 3 * nf || s.rho.size() < nf || s.p.size() < nf)
    throw std::invalid_argument("reference_gauges: snapshot arrays shorter than its particle counts");
  const int up = dim - 1;  // vertical axis
  std::vector<double> x(3 * nf, 0.0);  // case frame; unused axes 0
  for (size_t i = 0; i < nf; ++i)
    for (int d = 0; d < dim; ++d) x[3 * i + d] = s.pos[3 * i + d] - ctx.origin[d];
  const double support_factor = kernel_support_factor(ctx.kernel);
  const double support2 = with_kernel<3, double>(ctx.kernel, ctx.h, [](const auto& k) { return k.support2; });
  const CellHash grid(x, nf, dim, support_factor * ctx.h);
  const double need = std::ceil(spec.front_min_neighbours);
  const double band = spec.column_band > 0 ? spec.column_band : 2 * ctx.dx;
  double x_front = -std::numeric_limits<double>::infinity(), top = x_front;
  double ekin = 0, com[3] = {0, 0, 0};
  bool any_front = false, any_column = false;
  for (size_t i = 0; i < nf; ++i) {
    const double* xi = &x[3 * i];
    const double* v = &s.vel[3 * i];
    ekin += 0.5 * ctx.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int d = 0; d < 3; ++d) com[d] += xi[d];
    double c = 0;  // fluid neighbours within the support, itself excluded
    if (c < need)
      grid.for_each_near(xi, [&](uint32_t j, double r2) {
        c += (j != uint32_t(i) && r2 < support2);
        return c < need;
      });
    if (c < need) continue;  // stray: a droplet or a splash
    if (xi[0] > x_front) x_front = xi[0];
    any_front = true;
    if (xi[0] >= spec.column_wall_x && xi[0] <= spec.column_wall_x + band) {
      if (xi[up] > top) top = xi[up];
      any_column = true;
    }
  }
  const double a = spec.a;
  const double h_column = any_column ? top + 0.5 * ctx.dx : 0.0;
  std::vector<double> row = {s.t, a > 0 && ctx.g > 0 ? s.t * std::sqrt(2 * ctx.g / a) : kNaN};
  const double front = x_front + 0.5 * ctx.dx;
  row.push_back(any_front ? front : kNaN);
  row.push_back(a > 0 && any_front ? front / a : kNaN);
  row.push_back(h_column);
  row.push_back(a > 0 ? h_column / (2 * a) : kNaN);
  for (const auto& pr : spec.probes) {
    const double q[3] = {pr.position[0], dim > 1 ? pr.position[1] : 0.0, dim > 2 ? pr.position[2] : 0.0};
    double num = 0, den = 0, any = 0;
    if (dim == 1) probe_sums_of<1>(ctx.kernel, grid, s, q, ctx.h, num, den, any);
    if (dim == 2) probe_sums_of<2>(ctx.kernel, grid, s, q, ctx.h, num, den, any);
    if (dim == 3) probe_sums_of<3>(ctx.kernel, grid, s, q, ctx.h, num, den, any);
    row.push_back(any > 0 && den > 0 ? num / den : kNaN);
  }
  row.push_back(ekin);
  const int ncom = dim == 3 ? 3 : 2;
  for (int d = 0; d < ncom; ++d) row.push_back(nf > 0 ? com[d] / double(nf) : kNaN);
  return row;
}

}  // namespace gridsph::testing
