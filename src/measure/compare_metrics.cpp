#include "measure/compare_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gridsph {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The deviation of one pair under the NaN policy: 0 if both NaN, NaN if one is.
double pair_dev(double a, double b) {
  const bool na = std::isnan(a), nb = std::isnan(b);
  if (na && nb) return 0.0;
  if (na || nb) return kNaN;
  return a - b;
}


std::vector<double> scaled(const std::vector<double>& v, double s) {
  std::vector<double> r(v.size());
  for (size_t i = 0; i < v.size(); ++i) r[i] = v[i] * s;
  return r;
}

}  // namespace

double mse_range(const std::vector<double>& a, const std::vector<double>& b, size_t begin, size_t end) {
  end = std::min({end, a.size(), b.size()});
  if (begin >= end) return kNaN;
  double s = 0;
  for (size_t i = begin; i < end; ++i) {
    const double d = pair_dev(a[i], b[i]);
    s += d * d;
  }
  return s / double(end - begin);
}

double max_abs_dev_range(const std::vector<double>& a, const std::vector<double>& b, size_t begin, size_t end) {
  end = std::min({end, a.size(), b.size()});
  if (begin >= end) return kNaN;
  double m = 0;
  for (size_t i = begin; i < end; ++i) {
    const double d = std::abs(pair_dev(a[i], b[i]));
    if (std::isnan(d)) return kNaN;
    m = std::max(m, d);
  }
  return m;
}

size_t impact_index(const std::vector<double>& z_ref, double z_impact, size_t begin) {
  for (size_t i = begin; i < z_ref.size(); ++i)
    if (z_ref[i] >= z_impact) return i;
  return z_ref.size();
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

DeviationMetrics compare_series(const GaugeSeries& mode, const GaugeSeries& ref, double a, double z_impact) {
  const size_t n = std::min(mode.t.size(), ref.t.size());
  for (size_t i = 0; i < n; ++i) {
    const double tol = 1e-9 * std::max(1.0, std::abs(ref.t[i]));
    if (!(std::abs(mode.t[i] - ref.t[i]) <= tol))
      throw std::runtime_error(fmt::format("output time {} differs: t = {} here, {} in the reference (same case and "
                                           "time.output_interval needed)", i, mode.t[i], ref.t[i]));
  }
  size_t begin = 0;
  while (begin < n && !(ref.t[begin] > 0)) ++begin;

  DeviationMetrics m;
  m.n_times = n > begin ? n - begin : 0;
  m.mse = mse_range(mode.Z, ref.Z, begin, n);
  m.max_abs_dev = max_abs_dev_range(mode.Z, ref.Z, begin, n);
  const size_t imp = impact_index(ref.Z, z_impact, begin);
  m.t_impact = imp < ref.t.size() ? ref.t[imp] : kNaN;
  const size_t pre_end = std::min(imp, n);
  m.n_pre_impact = pre_end > begin ? pre_end - begin : 0;
  m.mse_pre_impact = mse_range(mode.Z, ref.Z, begin, pre_end);
  m.mse_H = mse_range(mode.H, ref.H, begin, n);
  double e_max = 0;
  for (size_t i = begin; i < std::min(n, ref.E_kin.size()); ++i)
    if (std::isfinite(ref.E_kin[i])) e_max = std::max(e_max, std::abs(ref.E_kin[i]));
  m.mse_ekin_rel = e_max > 0 ? mse_range(scaled(mode.E_kin, 1 / e_max), scaled(ref.E_kin, 1 / e_max), begin, n) : kNaN;
  m.mse_xcom = a > 0 ? mse_range(scaled(mode.x_com, 1 / a), scaled(ref.x_com, 1 / a), begin, n) : kNaN;
  return m;
}

}  // namespace gridsph
