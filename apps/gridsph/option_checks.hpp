#pragma once
// Checks of command-line values, as strict as the case reader's: a value that makes no sense
// (non-finite, negative or zero where a count, a time or a size is asked for, an unknown name) is
// an InputError naming the flag and the value (exit 2), never replaced by a default. Options are
// std::optional, so "not given" is never confused with a value.
#include <cmath>
#include <fmt/format.h>
#include <optional>
#include <string>
#include <vector>

#include "case/input_error.hpp"
#include "model/precision_names.hpp"

namespace gridsph::app {

[[noreturn]] inline void bad_option(const std::string& flag, const std::string& value, const std::string& why) {
  throw InputError("command line", 0, flag, value, why);
}

inline std::string option_text(double v) { return fmt::format("{}", v); }
inline std::string option_text(long long v) { return fmt::format("{}", v); }

// A time, a length, a count of particles: finite and > 0.
inline void check_positive(const char* flag, const std::optional<double>& v) {
  if (v && !(std::isfinite(*v) && *v > 0)) bad_option(flag, option_text(*v), "must be a finite number > 0");
}
// A count: at least `min`.
template <class Int>
void check_at_least(const char* flag, const std::optional<Int>& v, long long min, const char* meaning = "") {
  if (v && (long long)*v < min)
    bad_option(flag, option_text((long long)*v), fmt::format("must be at least {}{}", min, meaning));
}
inline void check_mode(const char* flag, const std::string& m) {
  if (!is_precision_name(m)) bad_option(flag, m, "unknown precision mode (expected " + precision_names_text() + ")");
}
inline void check_backend(const char* flag, const std::optional<std::string>& b) {
  if (b && *b != "cpu" && *b != "cuda") bad_option(flag, *b, "unknown backend (expected cpu or cuda)");
}

// The overrides the common options stand for, after their checks.
struct CommonRunOptions {
  std::optional<std::string> precision, backend;
  std::optional<int> threads;
  std::optional<double> t_end;

  void check() const {
    if (precision) check_mode("--precision", *precision);
    check_backend("--backend", backend);
    check_at_least("--threads", threads, 0, " (0: all cores)");
    if (threads && *threads > 4096) bad_option("--threads", option_text((long long)*threads), "must be at most 4096");
    check_positive("--t-end", t_end);
  }
  // Appends them to sets as case-key overrides (the case reader checks them once more).
  void add_sets(std::vector<std::string>& sets) const {
    if (precision) sets.push_back("run.precision=\"" + *precision + "\"");
    if (backend) sets.push_back("run.backend=\"" + *backend + "\"");
    if (threads) sets.push_back(fmt::format("run.threads={}", *threads));
    if (t_end) sets.push_back(fmt::format("time.t_end={:.17g}", *t_end));
  }
};

}  // namespace gridsph::app
