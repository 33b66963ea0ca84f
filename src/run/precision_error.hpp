#pragma once
// The precision error before chaos (gridsph compare): every mode and the double reference built
// from the same case and stepped side by side with one fixed time step, so that their steps line
// up; after every few steps, the RMS distance between each mode's fluid particles and double's
// (matched by id, in units of dx). Over the first few hundred steps the flow has not yet
// amplified anything (it does from about 0.08 s in the dam break), so this distance is the
// mode's own rounding, and it ranks the modes where one run's surge front cannot.
//
// The growth rate is the slope of an exponential fit, ln(rms) = c + rate * t, over the second
// half of the steps (the first samples are dominated by the rounding of the initial positions
// to the mode's storage); growth_second_half = rms(N) / rms(N/2) says the same without a model
// (before chaos the growth is closer to linear in t than exponential: factor ~2). The "floor" series is a perturbed double (run/perturbation.hpp) in
// the same lockstep: how fast double's own last bit grows.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "model/case_config.hpp"
#include "run/perturbation.hpp"

namespace gridsph {

struct PrecisionErrorOptions {
  long long steps = 400;       // the first N steps; 0: nothing is run
  double dt = 0;               // fixed step [s]; 0: time.dt if > 0, else 0.9 x double's stable step at t = 0
  long long sample_every = 0;  // 0: max(1, steps / 200)
  std::vector<std::string> modes;      // each compared with a double reference ("double": a second double solver)
  std::optional<Perturbation> floor;   // adds the series "floor": the perturbed double
  std::function<bool()> stop;          // polled every step; true stops early (interrupted)
};

struct PrecisionErrorSeries {
  std::string name;                // the mode, or "floor"
  std::vector<double> rms_dx;      // one per sample
  double rms_end = 0;              // at the last sample
  double rate_per_s = 0;           // exponential fit over the second half [1/s]
  double growth_second_half = 0;   // rms at the end / rms at step steps / 2
  size_t unmatched_end = 0;        // particles present in only one of the two at the end
};

struct PrecisionErrorResult {
  long long steps = 0;             // steps done
  double dt = 0;
  std::string dt_source;           // "time.dt", "--precision-dt" or "0.9 x double's stable step at t = 0"
  double dt_stable_min = 0;        // the smallest stable step double had over the run
  bool interrupted = false;
  long long dt_exceeds_stable_step = -1;  // first step at which dt > double's stable step (-1: never)
  double fit_t0 = 0;               // the fit uses the samples with t >= fit_t0
  std::vector<long long> step;     // sample steps (0 = the initial particles)
  std::vector<double> t;
  std::vector<PrecisionErrorSeries> series;
  const PrecisionErrorSeries* find(const std::string& name) const {
    for (const auto& s : series)
      if (s.name == name) return &s;
    return nullptr;
  }
};

// The fixed step the run will use, and where it comes from (0: decided on the first step, 0.9 x
// double's stable step with the fluid at rest).
double precision_error_dt(const CaseConfig& cfg, double requested, std::string* source = nullptr);

// Runs the lockstep. Exceptions: InputError / std::invalid_argument for a mode that cannot be
// built, SolverError if a solver fails.
PrecisionErrorResult run_precision_error(const CaseConfig& cfg, const PrecisionErrorOptions& opt);

// OUT/precision_error.csv (step, t, then rms_dx_<name> per series, one row per sample) and
// OUT/precision_error.json (dt, its source, the fit start, the first step where dt exceeded the
// stable step, steps, interrupted, and each series' summary). read_ throws std::runtime_error
// when a file is missing or malformed, and recomputes the summaries from the samples.
void write_precision_error(const std::string& dir, const PrecisionErrorResult& r);
PrecisionErrorResult read_precision_error(const std::string& dir);

// Fills rms_end and rate_per_s of every series from the samples (fit over t >= fit_t0 = the
// time of step steps / 2).
void summarize_precision_error(PrecisionErrorResult& r);

}  // namespace gridsph
