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

namespace {

// The output times must agree on the common rows (compare_series and the windows).
size_t common_rows(const GaugeSeries& mode, const GaugeSeries& ref) {
  const size_t n = std::min(mode.t.size(), ref.t.size());
  for (size_t i = 0; i < n; ++i) {
    const double tol = 1e-9 * std::max(1.0, std::abs(ref.t[i]));
    if (!(std::abs(mode.t[i] - ref.t[i]) <= tol))
      throw std::runtime_error(fmt::format("output time {} differs: t = {} here, {} in the reference (same case and "
                                           "time.output_interval needed)", i, mode.t[i], ref.t[i]));
  }
  return n;
}

}  // namespace

DeviationMetrics compare_series(const GaugeSeries& mode, const GaugeSeries& ref, double a, double z_impact) {
  const size_t n = common_rows(mode, ref);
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

namespace {

bool in_window(double t, const TimeWindow& w) {
  const double tol = 1e-9 * std::max(1.0, std::abs(w.t_hi));
  if (!(t > 0) || !(t > w.t_lo + 1e-9 * std::max(1.0, std::abs(w.t_lo)))) return false;
  return w.include_hi ? t <= w.t_hi + tol : t < w.t_hi - tol;
}

// Mean of (a_i - b_i)^2 over the indices (NaN policy of mse_range; NaN over no index).
double mse_indices(const std::vector<double>& a, const std::vector<double>& b, const std::vector<size_t>& idx,
                   double scale = 1.0) {
  double s = 0;
  size_t n = 0;
  for (size_t i : idx) {
    if (i >= a.size() || i >= b.size()) continue;
    const double d = pair_dev(a[i] * scale, b[i] * scale);
    s += d * d;
    ++n;
  }
  return n ? s / double(n) : kNaN;
}

}  // namespace

double default_window_width(double t_end) {
  if (!(t_end > 0) || !std::isfinite(t_end)) return kNaN;
  const double target = t_end / 10;
  double p = std::pow(10.0, std::floor(std::log10(target)));
  for (;;) {
    for (double m : {1.0, 2.0, 5.0})
      if (m * p >= target * (1 - 1e-12)) return m * p;
    p *= 10;
  }
}

std::vector<TimeWindow> compare_windows(double t_end, double t_impact, double width) {
  std::vector<TimeWindow> w;
  if (std::isfinite(t_impact))
    w.push_back({"pre_impact", 0.0, t_impact, false});
  else
    w.push_back({"pre_impact", 0.0, t_end, true});
  if (width > 0 && std::isfinite(width) && t_end > 0) {
    const long long n = (long long)std::ceil(t_end / width * (1 - 1e-12));
    for (long long k = 0; k < n; ++k) {
      const double lo = double(k) * width, hi = k + 1 == n ? t_end : double(k + 1) * width;
      w.push_back({fmt::format("{:g}-{:g}", lo, hi), lo, hi, true});
    }
  }
  return w;
}

std::vector<WindowMetrics> window_metrics(const GaugeSeries& mode, const GaugeSeries& ref, double a,
                                          const std::vector<TimeWindow>& windows) {
  const size_t n = common_rows(mode, ref);
  double e_max = 0;
  for (size_t i = 0; i < std::min(n, ref.E_kin.size()); ++i)
    if (ref.t[i] > 0 && std::isfinite(ref.E_kin[i])) e_max = std::max(e_max, std::abs(ref.E_kin[i]));
  std::vector<WindowMetrics> out;
  for (const auto& w : windows) {
    std::vector<size_t> idx;
    for (size_t i = 0; i < n; ++i)
      if (in_window(ref.t[i], w)) idx.push_back(i);
    WindowMetrics m;
    m.window = w;
    m.n_times = idx.size();
    m.mse = mse_indices(mode.Z, ref.Z, idx);
    m.mse_H = mse_indices(mode.H, ref.H, idx);
    m.mse_ekin_rel = e_max > 0 ? mse_indices(mode.E_kin, ref.E_kin, idx, 1 / e_max) : kNaN;
    m.mse_xcom = a > 0 ? mse_indices(mode.x_com, ref.x_com, idx, 1 / a) : kNaN;
    out.push_back(m);
  }
  return out;
}

GaugeBand ensemble_band(const std::vector<const GaugeSeries*>& members) {
  GaugeBand b;
  if (members.empty()) return b;
  size_t n = members.front()->t.size();
  for (const auto* m : members) n = std::min(n, common_rows(*m, *members.front()));
  b.t.assign(members.front()->t.begin(), members.front()->t.begin() + long(n));
  b.lo.t = b.hi.t = b.t;
  auto fill = [&](std::vector<double> GaugeSeries::*f) {
    for (const auto* m : members)
      if ((m->*f).size() < n) return;  // a member lacks the gauge: no band for it
    (b.lo.*f).assign(n, kNaN);
    (b.hi.*f).assign(n, kNaN);
    for (size_t i = 0; i < n; ++i) {
      double lo = kNaN, hi = kNaN;
      for (const auto* m : members) {
        const double v = (m->*f)[i];
        if (std::isnan(v)) continue;
        lo = std::isnan(lo) ? v : std::min(lo, v);
        hi = std::isnan(hi) ? v : std::max(hi, v);
      }
      (b.lo.*f)[i] = lo;
      (b.hi.*f)[i] = hi;
    }
  };
  fill(&GaugeSeries::Z);
  fill(&GaugeSeries::H);
  fill(&GaugeSeries::E_kin);
  fill(&GaugeSeries::x_com);
  return b;
}

BandFractions inside_band(const GaugeSeries& mode, const GaugeBand& band) {
  GaugeSeries t_only;
  t_only.t = band.t;
  const size_t n = common_rows(mode, t_only);
  BandFractions r;
  auto frac = [&](const std::vector<double>& v, const std::vector<double>& lo, const std::vector<double>& hi) {
    size_t in = 0, count = 0;
    for (size_t i = 0; i < n; ++i) {
      if (!(band.t[i] > 0)) continue;
      if (i >= v.size() || i >= lo.size() || i >= hi.size()) return kNaN;
      ++count;
      if (std::isnan(lo[i])) {
        in += std::isnan(v[i]) ? 1 : 0;
      } else if (v[i] >= lo[i] && v[i] <= hi[i]) {
        ++in;
      }
    }
    return count ? double(in) / double(count) : kNaN;
  };
  for (size_t i = 0; i < n; ++i) r.n_times += band.t[i] > 0 ? 1 : 0;
  r.Z = frac(mode.Z, band.lo.Z, band.hi.Z);
  r.H = frac(mode.H, band.lo.H, band.hi.H);
  r.E_kin = frac(mode.E_kin, band.lo.E_kin, band.hi.E_kin);
  r.x_com = frac(mode.x_com, band.lo.x_com, band.hi.x_com);
  return r;
}

double rms_distance_by_id(const Snapshot& a, const Snapshot& b, double dx, size_t* unmatched) {
  size_t i = 0, j = 0, miss = 0, n = 0;
  double s = 0;
  while (i < a.n_fluid || j < b.n_fluid) {
    if (j >= b.n_fluid || (i < a.n_fluid && a.id[i] < b.id[j])) {
      ++miss, ++i;
    } else if (i >= a.n_fluid || b.id[j] < a.id[i]) {
      ++miss, ++j;
    } else {
      for (int d = 0; d < 3; ++d) {
        const double e = a.pos[3 * i + size_t(d)] - b.pos[3 * j + size_t(d)];
        s += e * e;
      }
      ++n, ++i, ++j;
    }
  }
  if (unmatched) *unmatched = miss;
  return n ? std::sqrt(s / double(n)) / dx : kNaN;
}

double exponential_rate(const std::vector<double>& t, const std::vector<double>& y) {
  double st = 0, sy = 0, stt = 0, sty = 0;
  size_t n = 0;
  for (size_t i = 0; i < std::min(t.size(), y.size()); ++i) {
    if (!(y[i] > 0) || !std::isfinite(y[i]) || !std::isfinite(t[i])) continue;
    const double ly = std::log(y[i]);
    st += t[i], sy += ly, stt += t[i] * t[i], sty += t[i] * ly;
    ++n;
  }
  if (n < 2) return kNaN;
  const double den = double(n) * stt - st * st;
  if (!(std::abs(den) > 1e-300) || !(den > 1e-12 * double(n) * stt)) return kNaN;
  return (double(n) * sty - st * sy) / den;
}

}  // namespace gridsph
