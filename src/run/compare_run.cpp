#include "run/compare_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "case/case_limits.hpp"
#include "case/case_reader.hpp"
#include "case/input_error.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_writer.hpp"
#include "model/precision_names.hpp"
#include "run/run_loop.hpp"

namespace fs = std::filesystem;

namespace gridsph {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{}", v);
}

// A field of compare.csv: no commas, quotes or line breaks (they are replaced).
std::string field(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '"' || c == '\n' || c == '\r') c = ' ';
  return s;
}

std::string join_row(const std::vector<std::string>& f) {
  std::string s;
  for (size_t i = 0; i < f.size(); ++i) s.append(i ? "," : "").append(f[i]);
  return s.append("\n");
}

void prepare_compare_dir(const CompareOptions& opt) {
  const fs::path dir(opt.out_dir);
  if (fs::exists(dir) && !fs::is_empty(dir)) {
    if (!opt.overwrite)
      throw InputError(opt.out_dir, 0, "--out", opt.out_dir,
                       "the output folder exists and is not empty (use --overwrite to replace it, or --resume to "
                       "continue an interrupted comparison)");
    if (!fs::exists(dir / "compare.json") && !fs::exists(dir / "compare.csv"))
      throw InputError(opt.out_dir, 0, "--out", opt.out_dir,
                       "refusing to overwrite a folder that is not a gridsph compare folder");
    fs::remove_all(dir);
  }
  fs::create_directories(dir);
}

// The columns of a gauges.csv table that the comparison uses: t and Z are required (a
// std::runtime_error names the file), H, E_kin and x_com are optional.
int column(const CsvTable& t, const std::string& name) {
  for (size_t i = 0; i < t.header.size(); ++i)
    if (t.header[i] == name) return int(i);
  return -1;
}

GaugeSeries gauge_series(const CsvTable& table, const std::string& source) {
  const int it = column(table, "t"), iz = column(table, "Z");
  if (it < 0 || iz < 0) throw std::runtime_error(fmt::format("{}: no t or Z column", source));
  const int ih = column(table, "H"), ie = column(table, "E_kin"), ix = column(table, "x_com");
  GaugeSeries g;
  for (const auto& row : table.rows) {
    g.t.push_back(row[size_t(it)]);
    g.Z.push_back(row[size_t(iz)]);
    if (ih >= 0) g.H.push_back(row[size_t(ih)]);
    if (ie >= 0) g.E_kin.push_back(row[size_t(ie)]);
    if (ix >= 0) g.x_com.push_back(row[size_t(ix)]);
  }
  return g;
}

std::optional<GaugeSeries> try_gauges(const fs::path& dir) {
  const fs::path p = dir / "gauges.csv";
  if (!fs::exists(p)) return std::nullopt;
  try {
    GaugeSeries g = gauge_series(read_csv(p.string()), p.string());
    if (g.t.empty()) return std::nullopt;
    return g;
  } catch (const std::runtime_error&) {
    return std::nullopt;
  }
}

std::string fixed(double v, int digits) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : num(v); }
std::string sci(double v) { return std::isfinite(v) ? fmt::format("{:.3e}", v) : num(v); }
std::string ratio_text(double v) {
  if (!std::isfinite(v)) return num(v);
  return fmt::format("{:.3g}", v);
}

double ratio(double v, double floor) {
  if (std::isnan(v) || std::isnan(floor)) return kNaN;
  if (floor == 0) return v == 0 ? kNaN : std::numeric_limits<double>::infinity();
  return v / floor;
}

std::string member_dir(int k) { return k == 1 ? std::string("floor") : fmt::format("floor_{}", k); }

// ---- The parts of each run (OUT/compare_state.json) -------------------------------------------
// Every run_case call of a run is a part: recorded as started before it runs and as finished
// (its loop and total time, its steps) when it returns. A part still "started" when the
// comparison is resumed was killed: its time is lost, the run's timing is incomplete.
struct Part {
  bool finished = false;
  double loop_s = 0, total_s = 0;
  long long steps_this_run = 0;
  std::string status;
};

class CompareState {
 public:
  explicit CompareState(fs::path path) : path_(std::move(path)) {}
  void load() {
    std::ifstream in(path_);
    if (!in) return;
    try {
      nlohmann::json j;
      in >> j;
      for (const auto& [dir, list] : j.at("runs").items())
        for (const auto& e : list)
          runs_[dir].push_back({e.at("finished").get<bool>(), e.value("loop_s", 0.0), e.value("total_s", 0.0),
                                e.value("steps_this_run", 0LL), e.value("status", std::string())});
    } catch (const std::exception&) {
      runs_.clear();  // a damaged state only costs the timing of the earlier parts
    }
  }
  std::vector<Part>& parts(const std::string& dir) { return runs_[dir]; }
  void save() const {
    nlohmann::json j;
    j["runs"] = nlohmann::json::object();
    for (const auto& [dir, list] : runs_) {
      auto& a = j["runs"][dir] = nlohmann::json::array();
      for (const auto& p : list)
        a.push_back({{"finished", p.finished},
                     {"loop_s", p.loop_s},
                     {"total_s", p.total_s},
                     {"steps_this_run", p.steps_this_run},
                     {"status", p.status}});
    }
    write_file_atomic(path_.string(), j.dump(2) + "\n");
  }

 private:
  fs::path path_;
  std::map<std::string, std::vector<Part>> runs_;
};

// What compare needs of one run, from its RunResult or, for a run kept on resume, its run.json.
struct RunRecord {
  int exit_code = 0;
  std::string status, message, backend;
  long long steps = 0;
  size_t fluid = 0, boundary = 0;
  int threads = 0;
  double loop_s = 0, total_s = 0;  // all parts
  int parts = 0;
  bool timing_complete = true;
};

bool read_run_json(const fs::path& dir, RunRecord& r) {
  std::ifstream in(dir / "run.json");
  if (!in) return false;
  try {
    nlohmann::json j;
    in >> j;
    r.status = j.at("status").get<std::string>();
    r.exit_code = j.value("exit_code", 0);
    r.message = j.value("message", std::string());
    r.backend = j.value("backend", std::string());
    r.steps = j.value("steps", 0LL);
    r.fluid = j.at("particles").value("fluid", size_t(0));
    r.boundary = j.at("particles").value("boundary", size_t(0));
    r.threads = j.value("threads", 0);
    r.loop_s = j.at("wall_time_s").value("loop", 0.0);
    r.total_s = j.at("wall_time_s").value("total", 0.0);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

void sum_parts(const std::vector<Part>& parts, RunRecord& r) {
  if (parts.empty()) {  // no record (a folder from elsewhere): the last part's time from run.json
    r.parts = 1;
    return;
  }
  r.loop_s = r.total_s = 0;
  r.parts = int(parts.size());
  r.timing_complete = true;
  for (const auto& p : parts) {
    if (!p.finished) r.timing_complete = false;
    r.loop_s += p.loop_s;
    r.total_s += p.total_s;
  }
}

// One planned run: the case, its perturbation (members of the floor), and its folder.
struct PlannedRun {
  std::string rel;
  CaseConfig cfg;
  std::optional<Perturbation> perturbation;
};

RunRecord execute(const PlannedRun& pr, const fs::path& out, bool resuming, CompareState& state,
                  const CompareOptions& opt) {
  const fs::path dir = out / pr.rel;
  auto& parts = state.parts(pr.rel);
  RunRecord rec;
  if (resuming && read_run_json(dir, rec) && (rec.status == "completed" || rec.status == "failed")) {
    sum_parts(parts, rec);
    if (opt.log) opt.log(fmt::format("compare: {}: kept ({}, {} steps)", pr.rel, rec.status, rec.steps));
    return rec;
  }
  const bool cont = resuming && fs::exists(dir / "checkpoint.bin") && fs::exists(dir / "case.toml");
  if (!cont) {
    parts.clear();
    if (resuming && fs::exists(dir)) fs::remove_all(dir);  // a run killed before its first checkpoint
  }
  parts.push_back({});
  state.save();
  RunOptions ro;
  ro.out_dir = dir.string();
  ro.overwrite = true;
  ro.quiet = true;
  ro.progress_tty = false;
  ro.resume = cont;
  ro.max_steps = opt.max_steps;
  if (opt.log) opt.log(fmt::format("compare: {} -> {}{}", pr.rel, ro.out_dir, cont ? " (resumed from its checkpoint)" : ""));
  const RunResult rr = pr.perturbation ? run_perturbed(pr.cfg, *pr.perturbation, ro) : run_case(pr.cfg, ro);
  // A resumed run's own count of steps this time: its total minus what the checkpoint had.
  long long before = 0;
  for (size_t i = 0; i + 1 < parts.size(); ++i) before += parts[i].steps_this_run;
  parts.back() = {true, rr.wall_loop_s, rr.wall_total_s, rr.steps - before, rr.status};
  state.save();
  rec.exit_code = rr.exit_code;
  rec.status = rr.status;
  rec.message = rr.message;
  rec.backend = rr.backend;
  rec.steps = rr.steps;
  rec.fluid = rr.fluid;
  rec.boundary = rr.boundary;
  rec.threads = rr.threads;
  sum_parts(parts, rec);
  if (opt.log)
    opt.log(fmt::format("compare: {} {}: {} steps, loop {:.3f} s{}", pr.rel, rr.status, rr.steps, rr.wall_loop_s,
                        rr.message.empty() ? "" : " (" + rr.message + ")"));
  return rec;
}

// SIGINT/SIGTERM while the precision error runs (outside run_case, whose handler only its own
// loop sees): stop it and the comparison, resumably.
std::atomic<int> g_compare_stop{0};
extern "C" void on_compare_signal(int) { g_compare_stop.fetch_add(1); }

nlohmann::json options_json(const CaseConfig& cfg, const CompareOptions& opt, const std::vector<std::string>& modes) {
  nlohmann::json j;
  j["program"] = "gridsph compare";
  j["version"] = GRIDSPH_VERSION;
  j["case"] = cfg.name;
  j["source"] = cfg.source;
  j["modes"] = modes;
  j["repeat"] = opt.repeat;
  // Absolute, so that --resume from another folder finds it.
  j["reference"] = opt.reference_dir.empty() ? std::string() : fs::absolute(opt.reference_dir).lexically_normal().string();
  j["floor"] = opt.floor;
  j["floor_perturbation"] = perturbation_name(opt.floor_perturbation);
  j["ensemble"] = opt.ensemble;
  j["precision_steps"] = opt.precision_steps;
  j["precision_dt"] = opt.precision_dt;
  j["window"] = opt.window;
  j["skip_refused"] = opt.skip_refused;
  j["plots"] = opt.plots;
  j["plot_time"] = opt.plot_time ? nlohmann::json(*opt.plot_time) : nlohmann::json(nullptr);
  j["validation"] = opt.validation;
  return j;
}

double mean_finite(const std::vector<double>& v) {
  double s = 0;
  size_t n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x, ++n;
  return n ? s / double(n) : kNaN;
}

}  // namespace

std::vector<std::string> compare_mode_order(const std::vector<std::string>& modes) {
  std::vector<std::string> out{"double"};
  for (const auto& m : modes) {
    if (!is_precision_name(m))
      throw InputError("--modes", 0, "--modes", m, "unknown mode (expected " + precision_names_text() + ")");
    if (std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
  }
  return out;
}

double compare_far_wall_x(const CaseConfig& cfg) { return cfg.tank ? cfg.tank->inner.max[0] : cfg.domain.max[0]; }

std::vector<std::string> compare_csv_columns() {
  return {"mode",          "backend",         "particles",        "steps",           "elapsed_s",
          "particle_steps_per_s", "mse",      "mse_pre_impact",   "max_abs_dev",     "elapsed_total_s",
          "ratio_to_double", "speedup_vs_double", "mse_H",        "mse_ekin_rel",    "mse_xcom",
          "n_times",       "n_pre_impact",    "t_impact",         "elapsed_min_s",   "elapsed_max_s",
          "repeats",       "fluid",           "boundary",         "threads",         "status",
          "dir",
          // the chaos floor, the ensemble band, the precision error (appended)
          "mse_rel_floor", "mse_pre_impact_rel_floor", "mse_H_rel_floor", "mse_ekin_rel_rel_floor",
          "mse_xcom_rel_floor", "band_Z", "band_H", "band_ekin", "band_xcom", "perr_steps", "perr_dt",
          "perr_rms_dx", "perr_rate_per_s", "floor_perturbation", "ensemble", "parts", "timing", "message"};
}

void write_compare_csv(const std::string& path, const CompareResult& r) {
  std::string s = join_row(compare_csv_columns());
  std::vector<const ModeRow*> rows;
  for (const auto& m : r.rows) rows.push_back(&m);
  if (r.has_floor) rows.push_back(&r.floor);
  const DeviationMetrics* f = r.has_floor ? &r.floor.dev : nullptr;
  for (const ModeRow* mp : rows) {
    const ModeRow& m = *mp;
    const double lo = m.loop_s.empty() ? NAN : *std::min_element(m.loop_s.begin(), m.loop_s.end());
    const double hi = m.loop_s.empty() ? NAN : *std::max_element(m.loop_s.begin(), m.loop_s.end());
    const PrecisionErrorSeries* pe = r.perr ? r.perr->find(m.mode) : nullptr;
    auto rel = [&](double v, double DeviationMetrics::*fm) { return f ? num(ratio(v, f->*fm)) : num(NAN); };
    auto band = [&](double BandFractions::*b) { return m.band ? num((*m.band).*b) : num(NAN); };
    const std::vector<std::string> fields = {
        field(m.mode), field(m.backend), std::to_string(m.particles()), std::to_string(m.steps), num(m.elapsed_s),
        num(m.particle_steps_per_s), num(m.dev.mse), num(m.dev.mse_pre_impact), num(m.dev.max_abs_dev),
        num(m.elapsed_total_s), num(m.ratio_to_double), num(m.ratio_to_double > 0 ? 1 / m.ratio_to_double : NAN),
        num(m.dev.mse_H), num(m.dev.mse_ekin_rel), num(m.dev.mse_xcom), std::to_string(m.dev.n_times),
        std::to_string(m.dev.n_pre_impact), num(m.dev.t_impact), num(lo), num(hi), std::to_string(m.loop_s.size()),
        std::to_string(m.fluid), std::to_string(m.boundary), std::to_string(m.threads), field(m.status),
        field(m.dir),
        rel(m.dev.mse, &DeviationMetrics::mse), rel(m.dev.mse_pre_impact, &DeviationMetrics::mse_pre_impact),
        rel(m.dev.mse_H, &DeviationMetrics::mse_H), rel(m.dev.mse_ekin_rel, &DeviationMetrics::mse_ekin_rel),
        rel(m.dev.mse_xcom, &DeviationMetrics::mse_xcom), band(&BandFractions::Z), band(&BandFractions::H),
        band(&BandFractions::E_kin), band(&BandFractions::x_com),
        r.perr ? std::to_string(r.perr->steps) : std::string("0"), r.perr ? num(r.perr->dt) : num(NAN),
        pe ? num(pe->rms_end) : num(NAN), pe ? num(pe->rate_per_s) : num(NAN),
        r.has_floor ? perturbation_name(r.perturbation) : "", std::to_string(r.has_floor ? r.members.size() : 0),
        std::to_string(m.parts), m.timing_complete ? "complete" : "incomplete", field(m.message)};
    s += join_row(fields);
  }
  write_file_atomic(path, s);
}

namespace {

void write_windows_csv(const std::string& path, const CompareResult& r) {
  std::string s = join_row({"mode", "window", "t_lo", "t_hi", "n_times", "mse", "mse_H", "mse_ekin_rel", "mse_xcom",
                            "mse_rel_floor", "mse_H_rel_floor", "mse_ekin_rel_rel_floor", "mse_xcom_rel_floor"});
  std::vector<std::pair<std::string, const ModeRow*>> rows;
  for (const auto& m : r.rows) rows.push_back({m.mode, &m});
  if (r.has_floor) rows.push_back({"floor", &r.floor});
  for (size_t k = 0; k < r.members.size(); ++k) rows.push_back({fmt::format("member_{}", k + 1), &r.members[k]});
  for (const auto& [name, m] : rows)
    for (size_t w = 0; w < m->windows.size(); ++w) {
      const WindowMetrics& x = m->windows[w];
      const WindowMetrics* f = r.has_floor && w < r.floor.windows.size() ? &r.floor.windows[w] : nullptr;
      auto rel = [&](double v, double WindowMetrics::*fm) { return f ? num(ratio(v, f->*fm)) : num(NAN); };
      s += join_row({field(name), x.window.label, num(x.window.t_lo), num(x.window.t_hi),
                     std::to_string(x.n_times), num(x.mse), num(x.mse_H), num(x.mse_ekin_rel), num(x.mse_xcom),
                     rel(x.mse, &WindowMetrics::mse), rel(x.mse_H, &WindowMetrics::mse_H),
                     rel(x.mse_ekin_rel, &WindowMetrics::mse_ekin_rel), rel(x.mse_xcom, &WindowMetrics::mse_xcom)});
    }
  write_file_atomic(path, s);
}

void write_ensemble_csv(const std::string& path, const CompareResult& r) {
  std::string s = join_row({"member", "dir", "perturbation", "status", "steps", "n_times", "mse", "mse_pre_impact",
                            "max_abs_dev", "mse_H", "mse_ekin_rel", "mse_xcom", "band_Z", "band_H", "band_ekin",
                            "band_xcom", "elapsed_s"});
  for (size_t k = 0; k < r.members.size(); ++k) {
    const ModeRow& m = r.members[k];
    auto band = [&](double BandFractions::*b) { return m.band ? num((*m.band).*b) : num(NAN); };
    s += join_row({std::to_string(k + 1), field(m.dir), perturbation_name(r.perturbation), field(m.status),
                   std::to_string(m.steps), std::to_string(m.dev.n_times), num(m.dev.mse), num(m.dev.mse_pre_impact),
                   num(m.dev.max_abs_dev), num(m.dev.mse_H), num(m.dev.mse_ekin_rel), num(m.dev.mse_xcom),
                   band(&BandFractions::Z), band(&BandFractions::H), band(&BandFractions::E_kin),
                   band(&BandFractions::x_com), num(m.elapsed_s)});
  }
  write_file_atomic(path, s);
}

void write_band_csv(const std::string& path, const GaugeBand& b, double t_scale) {
  std::string s = join_row({"t", "T", "Z_lo", "Z_hi", "H_lo", "H_hi", "E_kin_lo", "E_kin_hi", "x_com_lo", "x_com_hi"});
  auto at = [](const std::vector<double>& v, size_t i) { return num(i < v.size() ? v[i] : NAN); };
  for (size_t i = 0; i < b.t.size(); ++i)
    s += join_row({num(b.t[i]), num(b.t[i] * t_scale), at(b.lo.Z, i), at(b.hi.Z, i), at(b.lo.H, i), at(b.hi.H, i),
                   at(b.lo.E_kin, i), at(b.hi.E_kin, i), at(b.lo.x_com, i), at(b.hi.x_com, i)});
  write_file_atomic(path, s);
}

}  // namespace

std::string compare_report_md(const CompareResult& r, const CaseConfig& cfg, const CompareOptions& opt) {
  std::string s;
  s += fmt::format("# gridsph compare: {}\n\n", cfg.name);
  s += "Laid out like Table 2 of the paper (elapsed time and MSE of the surge front against double)";
  s += r.has_floor ? ", with the chaos floor (double against perturbed double) as the last column.\n\n" : ".\n\n";
  std::vector<const ModeRow*> cols;
  for (const auto& m : r.rows) cols.push_back(&m);
  if (r.has_floor) cols.push_back(&r.floor);
  s += "| | ";
  for (const ModeRow* m : cols) s += (m->mode == "floor" ? std::string("floor") : m->mode) + " | ";
  s += "\n|---|";
  for (size_t i = 0; i < cols.size(); ++i) s += "---|";
  s += "\n";
  auto line = [&](const std::string& label, auto&& cell) {
    s += "| " + label + " | ";
    for (const ModeRow* m : cols) s += cell(*m) + " | ";
    s += "\n";
  };
  const bool ref_is_double = opt.reference_dir.empty();
  auto dash_for_ref = [&](const ModeRow& m, double v) {
    return ref_is_double && m.mode == "double" ? std::string("-") : m.status == "refused" ? std::string("refused")
                                                                                          : sci(v);
  };
  line(opt.repeat > 1 ? fmt::format("elapsed time [s] (loop, median of {})", opt.repeat) : "elapsed time [s] (loop)",
       [](const ModeRow& m) { return fixed(m.elapsed_s, 3) + (m.timing_complete ? "" : " (incomplete)"); });
  line("ratio to double (elapsed)", [](const ModeRow& m) { return fixed(m.ratio_to_double, 3); });
  line("speed-up vs double", [](const ModeRow& m) { return fixed(m.ratio_to_double > 0 ? 1 / m.ratio_to_double : NAN, 3); });
  line("MSE of Z", [&](const ModeRow& m) { return dash_for_ref(m, m.dev.mse); });
  line("MSE of Z before impact", [&](const ModeRow& m) { return dash_for_ref(m, m.dev.mse_pre_impact); });
  line("max abs deviation of Z", [&](const ModeRow& m) { return dash_for_ref(m, m.dev.max_abs_dev); });
  line("MSE of H", [&](const ModeRow& m) { return dash_for_ref(m, m.dev.mse_H); });
  line("MSE of E_kin (rel. to peak)", [&](const ModeRow& m) { return dash_for_ref(m, m.dev.mse_ekin_rel); });
  line("MSE of x_com / a", [&](const ModeRow& m) { return dash_for_ref(m, m.dev.mse_xcom); });
  if (r.has_floor) {
    const DeviationMetrics& f = r.floor.dev;
    auto rel = [&](double DeviationMetrics::*fm) {
      return [&, fm](const ModeRow& m) {
        return ref_is_double && m.mode == "double" ? std::string("-")
               : m.status == "refused"            ? std::string("refused")
                                                  : ratio_text(ratio(m.dev.*fm, f.*fm));
      };
    };
    line("MSE of Z / floor", rel(&DeviationMetrics::mse));
    line("MSE of Z before impact / floor", rel(&DeviationMetrics::mse_pre_impact));
    line("MSE of H / floor", rel(&DeviationMetrics::mse_H));
    line("MSE of E_kin / floor", rel(&DeviationMetrics::mse_ekin_rel));
    line("MSE of x_com / floor", rel(&DeviationMetrics::mse_xcom));
  }
  if (r.band) {
    auto frac = [](double BandFractions::*b) {
      return [b](const ModeRow& m) { return m.band ? fixed((*m.band).*b, 2) : std::string("-"); };
    };
    line("inside the band: Z", frac(&BandFractions::Z));
    line("inside the band: H", frac(&BandFractions::H));
    line("inside the band: E_kin", frac(&BandFractions::E_kin));
    line("inside the band: x_com", frac(&BandFractions::x_com));
  }
  if (r.perr && r.perr->steps > 0) {
    const auto& pe = *r.perr;
    line(fmt::format("precision error after {} steps [dx]", pe.steps), [&](const ModeRow& m) {
      const auto* se = pe.find(m.mode);
      return se ? sci(se->rms_end) : std::string("-");
    });
    line("its growth rate [1/s]", [&](const ModeRow& m) {
      const auto* se = pe.find(m.mode);
      return se ? fixed(se->rate_per_s, 1) : std::string("-");
    });
  }
  line("particle-steps/s", [](const ModeRow& m) { return sci(m.particle_steps_per_s); });
  line("steps", [](const ModeRow& m) { return std::to_string(m.steps); });
  line("status", [](const ModeRow& m) { return m.status; });
  s += "\nThe paper's Table 2 (GTX 480, 2866 particles, 100 s of simulated time): elapsed 60.700 s double, "
       "51.371 s grid, 34.086 s single; MSE - , 0.000073, 0.000509.\n\n";
  for (const auto& m : r.rows)
    if (!m.message.empty() && m.status == "refused") s += fmt::format("- {} refused: {}\n", m.mode, m.message);

  if (r.has_floor) {
    s += "## The chaos floor\n\n";
    s += "The dam break amplifies any difference: two double runs that differ in the last bit drift apart once the "
         "flow turns chaotic (from about 0.08 s in the 2D dam break), until they are as far apart as double and any "
         "other mode. One run of a mode against one run of double then measures the flow, not the precision. The "
         "floor is what double scores against itself when perturbed by an amount no precision mode would notice:\n\n";
    s += fmt::format("- Perturbation `{}`: {}.\n", perturbation_name(r.perturbation),
                     perturbation_text(Perturbation{r.perturbation, 1}, cfg));
    s += fmt::format("- {} perturbed double run{} (`floor`{}); the floor is the mean of their deviations from this "
                     "comparison's double run (`{}`), metric by metric.\n",
                     r.members.size(), r.members.size() == 1 ? "" : "s",
                     r.members.size() > 1 ? fmt::format(", `floor_2` .. `floor_{}`", r.members.size()) : "",
                     r.row("double") ? r.row("double")->dir : "double");
    s += "- `X / floor` is the mode's metric divided by the floor's: about 1 (within the members' spread, "
         "ensemble.csv) means as accurate as double for this flow; far above 1, less accurate. Below 1 happens "
         "too: a single run is one sample of a chaotic quantity.\n";
    if (!ref_is_double) s += "- The modes are measured against --reference, the floor against this double run.\n";
    s += fmt::format("- Time windows (compare_windows.csv): `pre_impact` = the output times before the reference "
                     "front reaches the far wall, then consecutive windows of {} s. While the floor is tiny "
                     "(before chaos) every mode is far above it; where the floor has risen to the modes' level, "
                     "the flow has forgotten the difference.\n\n",
                     num(r.window_width));
    struct Q {
      const char* name;
      double WindowMetrics::*f;
    };
    for (const Q& q : {Q{"Z", &WindowMetrics::mse}, Q{"H", &WindowMetrics::mse_H},
                       Q{"E_kin / peak", &WindowMetrics::mse_ekin_rel}, Q{"x_com / a", &WindowMetrics::mse_xcom}}) {
      s += fmt::format("MSE of {} per window: the floor (the members' mean), the members' range relative to "
                       "it, and each mode / floor\n\n| window [s] | n | floor | members / floor |",
                       q.name);
      std::vector<const ModeRow*> modes;
      for (const auto& m : r.rows)
        if (m.mode != "double" && m.status != "refused") modes.push_back(&m);
      for (const ModeRow* m : modes) s += " " + m->mode + " / floor |";
      s += "\n|---|---|---|---|";
      for (size_t i = 0; i < modes.size(); ++i) s += "---|";
      s += "\n";
      for (size_t w = 0; w < r.floor.windows.size(); ++w) {
        const WindowMetrics& fw = r.floor.windows[w];
        s += fmt::format("| {} | {} | {} |", fw.window.label == "pre_impact"
                                                 ? fmt::format("before impact (< {})", num(fw.window.t_hi))
                                                 : fw.window.label,
                         fw.n_times, sci(fw.*q.f));
        {
          double lo = kNaN, hi = kNaN;
          for (const auto& m : r.members) {
            if (w >= m.windows.size() || !std::isfinite(m.windows[w].*q.f)) continue;
            const double v = ratio(m.windows[w].*q.f, fw.*q.f);
            lo = std::isnan(lo) ? v : std::min(lo, v);
            hi = std::isnan(hi) ? v : std::max(hi, v);
          }
          s.append(" ").append(std::isnan(lo) ? std::string("-") : ratio_text(lo) + " - " + ratio_text(hi)).append(" |");
        }
        for (const ModeRow* m : modes)
          s.append(" ")
              .append(w < m->windows.size() ? ratio_text(ratio(m->windows[w].*q.f, fw.*q.f)) : std::string("-"))
              .append(" |");
        s += "\n";
      }
      s += "\n";
    }
  }
  if (r.band) {
    const size_t k = r.members.size();
    s += "## The ensemble band\n\n";
    s += fmt::format("At each output time the band spans the values of double and its {} perturbed run{} (min to "
                     "max; band.csv, the grey band in fig5_surge_front.png). `inside the band` is the fraction of "
                     "the output times t > 0 at which a mode lies in it. Before chaos the band is ulp-thin and no "
                     "mode is inside; afterwards a run that is as good as double falls inside with a probability of "
                     "about {}/{} = {:.2f} (a further member of {} exchangeable runs lies between their min and max "
                     "that often), so compare the fractions with the floor column (each member against the band "
                     "of the others, one run fewer), not with 1. More members (--ensemble K) make it sharper.\n\n",
                     k, k == 1 ? "" : "s", k, k + 2, double(k) / double(k + 2), k + 1);
  }
  if (r.perr && r.perr->steps > 0) {
    const auto& pe = *r.perr;
    s += "## The precision error before chaos\n\n";
    s += fmt::format("Every mode and double (and the floor's perturbed double) built from the same case and run in "
                     "lockstep for {} steps of one fixed dt = {:.6g} s ({}; t = {:.4g} s; double's smallest stable "
                     "step over them: {:.6g} s), before the flow amplifies anything. RMS distance of the fluid "
                     "particles to double's, matched by id, in units of dx (precision_error.csv, "
                     "precision_error.png). Growth: an exponential fit ln(rms) = c + rate t over the second half "
                     "(t >= {:.4g} s), and rms(end) / rms(half way); the first samples hold the rounding of the "
                     "initial positions to each mode's storage. Double against a second double solver must be 0 "
                     "(the runs are deterministic).{}{}\n\n",
                     pe.steps, pe.dt, pe.dt_source, double(pe.steps) * pe.dt, pe.dt_stable_min, pe.fit_t0,
                     pe.dt_exceeds_stable_step >= 0
                         ? fmt::format(" Note: from step {} on the fixed dt exceeded double's stable step.",
                                       pe.dt_exceeds_stable_step)
                         : std::string(),
                     pe.interrupted ? " Interrupted: fewer steps than asked for." : "");
    s += "| | rms / dx at the end | growth rate [1/s] | rms(end) / rms(half way) | particles unmatched |\n"
         "|---|---|---|---|---|\n";
    for (const auto& se : pe.series)
      s += fmt::format("| {} | {} | {} | {} | {} |\n", se.name, sci(se.rms_end), fixed(se.rate_per_s, 1),
                       fixed(se.growth_second_half, 2), se.unmatched_end);
    s += "\n";
  }
  s += "## What the numbers are\n\n";
  const ModeRow* d = r.rows.empty() ? nullptr : &r.rows.front();
  s += fmt::format("- Case `{}` ({}), {} particles ({} fluid, {} boundary), t_end = {} s, output every {} s; "
                   "backend {}, threads {} (0: OpenMP default).\n",
                   cfg.name, cfg.source, d ? d->particles() : 0, d ? d->fluid : 0, d ? d->boundary : 0,
                   cfg.time.t_end, cfg.time.output_interval, d ? d->backend : cfg.run.backend,
                   d ? d->threads : cfg.run.threads);
  s += "- Elapsed time: wall time of the simulation loop (RunResult::wall_loop_s; output writing inside the loop "
       "included, setup excluded)" +
       std::string(opt.repeat > 1 ? fmt::format(", median of {} repeats run alternately (d g s d g s ...)", opt.repeat)
                                  : std::string(", one run each")) +
       "; the whole run's time is elapsed_total_s in compare.csv. Ratio = elapsed(mode) / elapsed(double). A "
       "resumed run sums its parts; `(incomplete)`: a part was killed and its time is lost.\n";
  s += fmt::format("- Reference: {}. Every mode samples its gauges at the same output times (the steps land on "
                   "them exactly); t = 0 is left out.\n",
                   ref_is_double ? "the double run of this comparison (`" + r.reference + "`)"
                                 : "the run folder `" + r.reference + "` (--reference)");
  s += "- MSE of Z: mean over the output times of (Z_mode - Z_ref)^2, Z = x_front / a (a = " + num(r.a) +
       " m). Max abs deviation: max |Z_mode - Z_ref|.\n";
  s += fmt::format("- Before impact: only the output times before the reference front first reaches "
                   "Z >= x_wall/a - 0.5 = {} (x_wall = {} m, the tank's far wall tank.max[0], or domain.max[0] "
                   "without a tank); {}.\n",
                   fixed(r.z_impact, 4), num(r.x_wall),
                   d && std::isfinite(d->dev.t_impact)
                       ? fmt::format("the reference reached it at t = {} s ({} output times before)", d->dev.t_impact,
                                     d->dev.n_pre_impact)
                       : std::string("the reference did not reach it by t_end, so it equals the MSE of Z"));
  s += "- After impact the front is pinned at the wall; MSE of H = h_column/(2a), of E_kin (relative to the "
       "reference's peak) and of x_com/a keep measuring the flow.\n";
  s += "- The paper ran 100 s of simulated time on a GPU; compare like with like (same case, t_end, machine).\n";
  s += fmt::format("- An interrupted comparison (Ctrl-C, SIGTERM; with time.checkpoint_interval > 0 also a killed "
                   "one) continues with `gridsph compare --resume {}`.\n",
                   r.out_dir);
  return s;
}

CompareOptions load_compare_for_resume(const std::string& out_dir, CaseConfig* cfg) {
  const fs::path out(out_dir);
  const fs::path jpath = out / "compare.json", cpath = out / "case.toml";
  if (!fs::exists(jpath))
    throw InputError(out_dir, 0, "--resume", out_dir, "the folder holds no compare.json (not a gridsph compare folder)");
  if (!fs::exists(cpath))
    throw InputError(out_dir, 0, "--resume", out_dir,
                     "the folder holds no case.toml (written by an older gridsph compare, which cannot be resumed)");
  nlohmann::json j;
  try {
    std::ifstream in(jpath);
    in >> j;
  } catch (const std::exception& e) {
    throw InputError(jpath.string(), 0, "--resume", out_dir, std::string("compare.json cannot be read: ") + e.what());
  }
  CompareOptions opt;
  try {
    opt.modes = j.at("modes").get<std::vector<std::string>>();
    opt.repeat = j.at("repeat").get<int>();
    opt.reference_dir = j.at("reference").get<std::string>();
    opt.floor = j.at("floor").get<bool>();
    opt.floor_perturbation = parse_perturbation(j.at("floor_perturbation").get<std::string>(), "--resume");
    opt.ensemble = j.at("ensemble").get<int>();
    opt.precision_steps = j.at("precision_steps").get<long long>();
    opt.precision_dt = j.at("precision_dt").get<double>();
    opt.window = j.at("window").get<double>();
    opt.skip_refused = j.at("skip_refused").get<bool>();
    opt.plots = j.value("plots", true);
    if (j.contains("plot_time") && !j["plot_time"].is_null()) opt.plot_time = j["plot_time"].get<double>();
    opt.validation = j.value("validation", std::string());
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(jpath.string(), 0, "--resume", out_dir,
                     std::string("compare.json lacks a setting (written by an older gridsph compare?): ") + e.what());
  }
  opt.out_dir = out_dir;
  opt.resume = true;
  if (cfg) {
    *cfg = read_case_file(cpath.string());
    cfg->source = j.value("source", cfg->source);
  }
  return opt;
}

CompareResult run_compare(const CaseConfig& cfg_in, const CompareOptions& opt) {
  if (!(cfg_in.gauges.a > 0))
    throw InputError(cfg_in.source, 0, "gauges.a", "", "compare needs the length scale a > 0 (the front Z = x_front/a)");
  if (opt.repeat < 1) throw InputError("--repeat", 0, "--repeat", std::to_string(opt.repeat), "must be >= 1");
  if (opt.floor && opt.ensemble < 1)
    throw InputError("--ensemble", 0, "--ensemble", std::to_string(opt.ensemble), "must be at least 1");
  if (opt.precision_steps < 0)
    throw InputError("--precision-steps", 0, "--precision-steps", std::to_string(opt.precision_steps),
                     "must be at least 0 (0: no precision error)");
  const auto modes = compare_mode_order(opt.modes);
  std::map<std::string, std::string> refused;
  for (const auto& m : modes) {  // before anything runs
    try {
      check_mode_represents_case(cfg_in, m);
    } catch (const InputError& e) {
      if (!opt.skip_refused || m == "double") throw;
      refused[m] = e.message;
    }
  }
  const fs::path out(opt.out_dir);
  if (opt.resume) {
    if (!fs::exists(out / "compare.json"))
      throw InputError(opt.out_dir, 0, "--resume", opt.out_dir, "the folder holds no compare.json");
  } else {
    prepare_compare_dir(opt);
    write_file_atomic((out / "compare.json").string(), options_json(cfg_in, opt, modes).dump(2) + "\n");
    write_file_atomic((out / "case.toml").string(), write_case_toml(cfg_in));
  }
  CompareState state(out / "compare_state.json");
  if (opt.resume) state.load();

  CompareResult res;
  res.out_dir = opt.out_dir;
  res.a = cfg_in.gauges.a;
  res.x_wall = compare_far_wall_x(cfg_in);
  res.z_impact = res.x_wall / res.a - 0.5;
  res.has_floor = opt.floor;
  res.perturbation = opt.floor_perturbation;
  for (const auto& m : modes) {
    ModeRow row;
    row.mode = m;
    row.dir = opt.repeat > 1 ? m + "/rep1" : m;
    if (refused.count(m)) {
      row.status = "refused";
      row.message = refused[m];
      row.dir = "";
    }
    res.rows.push_back(row);
  }
  bool interrupted = false;

  // 1. The precision error (seconds; recomputed on resume unless it was complete).
  if (opt.precision_steps > 0) {
    bool reuse = false;
    if (opt.resume && fs::exists(out / "precision_error.json")) {
      try {
        PrecisionErrorResult old = read_precision_error(opt.out_dir);
        if (!old.interrupted && old.steps == opt.precision_steps) res.perr = std::move(old), reuse = true;
      } catch (const std::runtime_error&) {
      }
    }
    if (!reuse) {
      PrecisionErrorOptions po;
      po.steps = opt.precision_steps;
      po.dt = opt.precision_dt;
      for (const auto& m : modes)
        if (!refused.count(m)) po.modes.push_back(m);
      if (opt.floor) po.floor = Perturbation{opt.floor_perturbation, 1};
      g_compare_stop = 0;
      po.stop = [] { return g_compare_stop.load() > 0; };
      if (opt.log)
        opt.log(fmt::format("compare: precision error, {} fixed steps of every mode in lockstep", po.steps));
      auto old_int = std::signal(SIGINT, on_compare_signal);
      auto old_term = std::signal(SIGTERM, on_compare_signal);
      try {
        res.perr = run_precision_error(cfg_in, po);
      } catch (...) {
        std::signal(SIGINT, old_int);
        std::signal(SIGTERM, old_term);
        throw;
      }
      std::signal(SIGINT, old_int);
      std::signal(SIGTERM, old_term);
      write_precision_error(opt.out_dir, *res.perr);
      if (res.perr->interrupted) interrupted = true;
    }
  }

  // 2. The runs: the modes (repeats alternating), then the floor's members.
  const int n_members = opt.floor ? opt.ensemble : 0;
  for (int k = 1; k <= opt.repeat && !interrupted; ++k) {
    for (auto& row : res.rows) {
      if (row.status == "refused") continue;
      PlannedRun pr;
      pr.cfg = cfg_in;
      pr.cfg.run.precision = row.mode;
      pr.rel = opt.repeat > 1 ? fmt::format("{}/rep{}", row.mode, k) : row.mode;
      if (opt.log && opt.repeat > 1) opt.log(fmt::format("compare: {} (repeat {}/{})", row.mode, k, opt.repeat));
      const RunRecord rr = execute(pr, out, opt.resume, state, opt);
      row.loop_s.push_back(rr.loop_s);
      row.total_s.push_back(rr.total_s);
      row.parts = std::max(row.parts, rr.parts);
      if (!rr.timing_complete) row.timing_complete = false;
      if (k == 1) {
        row.steps = rr.steps;
        row.fluid = rr.fluid;
        row.boundary = rr.boundary;
        row.backend = rr.backend;
        row.threads = rr.threads;
        row.status = rr.status;
        row.message = rr.message;
      } else if (rr.status != "completed" && row.status == "completed") {
        row.status = rr.status;
      }
      if (rr.exit_code == kExitInterrupted) {
        interrupted = true;
        break;
      }
      if (rr.exit_code != kExitCompleted) res.exit_code = kExitFailed;
    }
  }
  for (int k = 1; k <= n_members; ++k) {
    ModeRow m;
    m.mode = k == 1 ? "floor" : fmt::format("floor_{}", k);
    m.dir = member_dir(k);
    if (!interrupted) {
      PlannedRun pr;
      pr.cfg = cfg_in;
      pr.cfg.run.precision = "double";
      pr.rel = m.dir;
      pr.perturbation = Perturbation{opt.floor_perturbation, k};
      const RunRecord rr = execute(pr, out, opt.resume, state, opt);
      m.loop_s = {rr.loop_s};
      m.total_s = {rr.total_s};
      m.parts = rr.parts;
      m.timing_complete = rr.timing_complete;
      m.steps = rr.steps;
      m.fluid = rr.fluid;
      m.boundary = rr.boundary;
      m.backend = rr.backend;
      m.threads = rr.threads;
      m.status = rr.status;
      m.message = rr.message;
      if (rr.exit_code == kExitInterrupted) interrupted = true;
      else if (rr.exit_code != kExitCompleted) res.exit_code = kExitFailed;
    }
    res.members.push_back(m);
  }
  if (interrupted) res.exit_code = kExitInterrupted;

  // 3. Times and deviations.
  res.reference = opt.reference_dir.empty() ? (out / res.rows.front().dir).string() : opt.reference_dir;
  const std::string ref_csv = (fs::path(res.reference) / "gauges.csv").string();
  std::optional<GaugeSeries> ref;
  try {
    ref = gauge_series(read_csv(ref_csv), ref_csv);
  } catch (const std::runtime_error& e) {
    if (!interrupted) throw;  // an interrupted comparison may not have its reference yet
    if (opt.log) opt.log(fmt::format("compare: no reference yet: {}", e.what()));
  }
  const std::optional<GaugeSeries> this_double = try_gauges(out / res.rows.front().dir);
  if (ref) {
    const DeviationMetrics d0 = compare_series(*ref, *ref, res.a, res.z_impact);
    res.windows = compare_windows(cfg_in.time.t_end, d0.t_impact,
                                  opt.window > 0 ? opt.window : default_window_width(cfg_in.time.t_end));
  }
  res.window_width = opt.window > 0 ? opt.window : default_window_width(cfg_in.time.t_end);
  const double t_double = median(res.rows.front().loop_s);
  auto timing = [&](ModeRow& row) {
    row.elapsed_s = median(row.loop_s);
    row.elapsed_total_s = median(row.total_s);
    row.particle_steps_per_s = row.elapsed_s > 0 ? double(row.steps) * double(row.particles()) / row.elapsed_s : 0;
    row.ratio_to_double = t_double > 0 ? row.elapsed_s / t_double : NAN;
  };
  auto nan_dev = [](ModeRow& row) {
    row.dev.mse = row.dev.mse_pre_impact = row.dev.max_abs_dev = NAN;
    row.dev.mse_H = row.dev.mse_ekin_rel = row.dev.mse_xcom = row.dev.t_impact = NAN;
  };
  std::map<std::string, GaugeSeries> series;  // by row mode / member name
  for (auto& row : res.rows) {
    timing(row);
    if (row.status == "refused" || row.status == "not_run" || !ref) {
      nan_dev(row);
      continue;
    }
    const std::string csv = (out / row.dir / "gauges.csv").string();
    try {
      GaugeSeries g = gauge_series(read_csv(csv), csv);
      row.dev = compare_series(g, *ref, res.a, res.z_impact);
      row.windows = window_metrics(g, *ref, res.a, res.windows);
      series[row.mode] = std::move(g);
    } catch (const std::runtime_error& e) {
      if (opt.log) opt.log(fmt::format("compare: {}: {}", row.mode, e.what()));
      nan_dev(row);
      if (row.status == "completed") row.status = "not_compared";
    }
  }
  // The floor: each member against this comparison's double run, then the mean.
  std::vector<const GaugeSeries*> band_members;
  std::vector<std::string> band_names;
  if (this_double) band_members.push_back(&*this_double), band_names.push_back("double");
  for (auto& m : res.members) {
    timing(m);
    if (m.status == "not_run" || !this_double || !ref) {
      nan_dev(m);
      continue;
    }
    const std::string csv = (out / m.dir / "gauges.csv").string();
    try {
      GaugeSeries g = gauge_series(read_csv(csv), csv);
      m.dev = compare_series(g, *this_double, res.a, res.z_impact);
      m.windows = window_metrics(g, *this_double, res.a, res.windows);
      series[m.mode] = std::move(g);
    } catch (const std::runtime_error& e) {
      if (opt.log) opt.log(fmt::format("compare: {}: {}", m.mode, e.what()));
      nan_dev(m);
      if (m.status == "completed") m.status = "not_compared";
    }
  }
  for (auto& m : res.members)
    if (series.count(m.mode)) band_members.push_back(&series[m.mode]), band_names.push_back(m.mode);
  if (res.has_floor) {
    ModeRow& f = res.floor;
    f.mode = "floor";
    if (!res.members.empty()) {
      const ModeRow& m1 = res.members.front();
      f.dir = m1.dir, f.backend = m1.backend, f.status = m1.status, f.message = m1.message;
      f.fluid = m1.fluid, f.boundary = m1.boundary, f.threads = m1.threads, f.steps = m1.steps;
      f.loop_s = m1.loop_s, f.total_s = m1.total_s, f.parts = m1.parts, f.timing_complete = m1.timing_complete;
      for (const auto& m : res.members)
        if (m.status != "completed" && f.status == "completed") f.status = m.status;
      f.dev = m1.dev;
    }
    timing(f);
    auto mean_of = [&](double DeviationMetrics::*fm) {
      std::vector<double> v;
      for (const auto& m : res.members) v.push_back(m.dev.*fm);
      return mean_finite(v);
    };
    for (double DeviationMetrics::*fm : {&DeviationMetrics::mse, &DeviationMetrics::mse_pre_impact,
                                         &DeviationMetrics::max_abs_dev, &DeviationMetrics::mse_H,
                                         &DeviationMetrics::mse_ekin_rel, &DeviationMetrics::mse_xcom})
      f.dev.*fm = mean_of(fm);
    f.windows.clear();
    for (size_t w = 0; w < res.windows.size(); ++w) {
      WindowMetrics x;
      x.window = res.windows[w];
      auto mean_w = [&](double WindowMetrics::*fm) {
        std::vector<double> v;
        for (const auto& m : res.members)
          if (w < m.windows.size()) v.push_back(m.windows[w].*fm);
        return mean_finite(v);
      };
      for (const auto& m : res.members)
        if (w < m.windows.size()) x.n_times = std::max(x.n_times, m.windows[w].n_times);
      x.mse = mean_w(&WindowMetrics::mse);
      x.mse_H = mean_w(&WindowMetrics::mse_H);
      x.mse_ekin_rel = mean_w(&WindowMetrics::mse_ekin_rel);
      x.mse_xcom = mean_w(&WindowMetrics::mse_xcom);
      f.windows.push_back(x);
    }
  }
  // The band and the fractions inside it.
  if (res.has_floor && band_members.size() >= 2) {
    try {
      res.band = ensemble_band(band_members);
      for (auto& row : res.rows)
        if (series.count(row.mode)) row.band = inside_band(series[row.mode], *res.band);
      // Each member against the band of the others (double and the other members).
      std::vector<double> fz, fh, fe, fx;
      for (size_t j = 1; j < band_members.size(); ++j) {
        std::vector<const GaugeSeries*> others;
        for (size_t i = 0; i < band_members.size(); ++i)
          if (i != j) others.push_back(band_members[i]);
        const BandFractions b = inside_band(*band_members[j], ensemble_band(others));
        for (auto& m : res.members)
          if (m.mode == band_names[j]) m.band = b;
        fz.push_back(b.Z), fh.push_back(b.H), fe.push_back(b.E_kin), fx.push_back(b.x_com);
      }
      BandFractions fb;
      fb.Z = mean_finite(fz), fb.H = mean_finite(fh), fb.E_kin = mean_finite(fe), fb.x_com = mean_finite(fx);
      res.floor.band = fb;
      double g = 0;
      for (int dd = 0; dd < cfg_in.dim; ++dd) g += cfg_in.physics.gravity[size_t(dd)] * cfg_in.physics.gravity[size_t(dd)];
      write_band_csv((out / "band.csv").string(), *res.band, std::sqrt(2 * std::sqrt(g) / res.a));
    } catch (const std::runtime_error& e) {
      if (opt.log) opt.log(fmt::format("compare: no band: {}", e.what()));
      res.band.reset();
    }
  }
  write_compare_csv((out / "compare.csv").string(), res);
  write_windows_csv((out / "compare_windows.csv").string(), res);
  if (res.has_floor) write_ensemble_csv((out / "ensemble.csv").string(), res);
  write_file_atomic((out / "report.md").string(), compare_report_md(res, cfg_in, opt));
  return res;
}

}  // namespace gridsph
