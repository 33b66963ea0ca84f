#pragma once
// Precision comparison metrics (gridsph compare): pure functions on gauge time series.
//
// A mode's run is compared with the reference run (double precision, the same case) at the same
// output times; run_case lands exactly on each output time, so row k of every mode's gauges.csv
// is the same instant t_k (checked here, to 1e-9 relative).
//
// Definitions (Z = x_front / a, the dimensionless surge front; rows with t = 0 are left out, as
// every mode starts from the same particles):
//   mse            mean over the output times t_k > 0 of (Z_mode(t_k) - Z_ref(t_k))^2
//   mse_pre_impact the same mean over the output times before the reference front first reaches
//                  the far wall, i.e. over the leading t_k > 0 with Z_ref(t_k) < z_impact, where
//                  z_impact = x_wall / a - 0.5 (x_front < x_wall - a/2); the first time
//                  Z_ref >= z_impact ends the range even if the front later recedes
//   max_abs_dev    max over t_k > 0 of |Z_mode - Z_ref|
//   mse_H          mean of (H_mode - H_ref)^2, H = h_column / (2a), the residual column height
//   mse_ekin_rel   mean of ((E_mode - E_ref) / max_k |E_ref|)^2, the kinetic energy relative to
//                  the reference's peak
//   mse_xcom       mean of ((x_com_mode - x_com_ref) / a)^2, the fluid's centre of mass
// After impact the front is pinned at the wall, so mse is dominated by the approach; H, E_kin
// and x_com keep measuring the flow after it.
// NaN policy: a pair where both values are NaN counts as equal (deviation 0); a pair where only
// one is NaN makes the metric NaN. A metric over no pairs is NaN. A mode whose run stopped early
// is compared over the common leading times only (n_times says how many).
#include <cstddef>
#include <string>
#include <vector>

#include "model/snapshot.hpp"


namespace gridsph {

// mean_{i in [begin, end)} (a_i - b_i)^2; end is clamped to min(a.size(), b.size()).
double mse_range(const std::vector<double>& a, const std::vector<double>& b, size_t begin, size_t end);
// max_{i in [begin, end)} |a_i - b_i|, same conventions (NaN over an empty range).
double max_abs_dev_range(const std::vector<double>& a, const std::vector<double>& b, size_t begin, size_t end);
// Index of the first i >= begin with z_ref[i] >= z_impact (z_ref.size() if none).
size_t impact_index(const std::vector<double>& z_ref, double z_impact, size_t begin = 0);
// Median (mean of the two middle values for an even count); NaN for an empty vector.
double median(std::vector<double> v);

// The gauge columns the comparison uses, as time series (read from gauges.csv by the compare
// driver). Missing optional series (H, E_kin, x_com) are empty.
struct GaugeSeries {
  std::vector<double> t, Z, H, E_kin, x_com;
};

struct DeviationMetrics {
  double mse = 0, mse_pre_impact = 0, max_abs_dev = 0;
  double mse_H = 0, mse_ekin_rel = 0, mse_xcom = 0;
  size_t n_times = 0;         // output times t > 0 compared
  size_t n_pre_impact = 0;    // of which before the reference's impact
  double t_impact = 0;        // first output time with Z_ref >= z_impact (NaN if never reached)
};

// Compares `mode` with `ref` (see the definitions above). a is the length scale [m] (for
// x_com), z_impact = x_wall / a - 0.5. Throws std::runtime_error if the output times of the
// common rows differ.
DeviationMetrics compare_series(const GaugeSeries& mode, const GaugeSeries& ref, double a, double z_impact);

// ---- Time windows (the chaos floor per window) ---------------------------------------------
// A window holds the output times t with t_lo < t <= t_hi (t < t_hi when !include_hi), t > 0.
// compare uses "pre_impact" = (0, t_impact) (the whole run if the reference never reaches the
// wall), then consecutive windows (0, w], (w, 2w], ... up to t_end.
struct TimeWindow {
  std::string label;
  double t_lo = 0, t_hi = 0;
  bool include_hi = true;
};
// The same metrics as compare_series over one window (E_kin relative to the reference's peak
// over the whole run, as mse_ekin_rel).
struct WindowMetrics {
  TimeWindow window;
  size_t n_times = 0;
  double mse = 0, mse_H = 0, mse_ekin_rel = 0, mse_xcom = 0;
};
// The smallest of 1, 2, 5 x 10^k that is >= t_end / 10 (t_end 0.3 -> 0.05, 1 -> 0.1, 3 -> 0.5,
// 100 -> 10): about ten windows whatever the run's length.
double default_window_width(double t_end);
// pre_impact (t_impact NaN: the whole run) and the consecutive windows of `width` up to t_end.
std::vector<TimeWindow> compare_windows(double t_end, double t_impact, double width);
// Throws std::runtime_error like compare_series.
std::vector<WindowMetrics> window_metrics(const GaugeSeries& mode, const GaugeSeries& ref, double a,
                                          const std::vector<TimeWindow>& windows);

// ---- The ensemble band ------------------------------------------------------------------------
// The band of an ensemble of runs (the double reference and its perturbed runs) at each output
// time: lo/hi = min/max over the members of each gauge (E_kin as it is, x_com in m). Members are
// compared over their common leading output times (times checked as in compare_series). A time
// where every member is NaN has a NaN band (a mode that is NaN there counts as inside).
struct GaugeBand {
  std::vector<double> t;
  GaugeSeries lo, hi;
};
GaugeBand ensemble_band(const std::vector<const GaugeSeries*>& members);
// Fraction of the output times t > 0 (common to `mode` and the band) at which the mode lies
// inside [lo, hi], per gauge (Z, H, E_kin, x_com; NaN for a gauge either side lacks).
struct BandFractions {
  double Z = 0, H = 0, E_kin = 0, x_com = 0;
  size_t n_times = 0;
};
BandFractions inside_band(const GaugeSeries& mode, const GaugeBand& band);

// ---- The precision error before chaos -----------------------------------------------------------
// RMS distance between the fluid particles of two snapshots matched by id (both ordered by id,
// fluid first, as Solver::snapshot gives them; particles removed from either are skipped and
// counted in *unmatched), divided by dx. NaN if no particle matches.
double rms_distance_by_id(const Snapshot& a, const Snapshot& b, double dx, size_t* unmatched = nullptr);
// Least-squares fit of ln y = c + rate * t over the points with y > 0 and finite; NaN with fewer
// than two such points or no spread in t.
double exponential_rate(const std::vector<double>& t, const std::vector<double>& y);

}  // namespace gridsph
