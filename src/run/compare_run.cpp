#include "run/compare_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "case/case_limits.hpp"
#include "case/input_error.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_writer.hpp"
#include "model/precision_names.hpp"
#include "run/run_loop.hpp"

namespace fs = std::filesystem;

namespace gridsph {
namespace {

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

void prepare_compare_dir(const CompareOptions& opt) {
  const fs::path dir(opt.out_dir);
  if (fs::exists(dir) && !fs::is_empty(dir)) {
    if (!opt.overwrite)
      throw InputError(opt.out_dir, 0, "--out", opt.out_dir,
                       "the output folder exists and is not empty (use --overwrite to replace it)");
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

std::string fixed(double v, int digits) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : num(v); }
std::string sci(double v) { return std::isfinite(v) ? fmt::format("{:.3e}", v) : num(v); }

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
          "dir"};
}

void write_compare_csv(const std::string& path, const CompareResult& r) {
  std::string s;
  const auto cols = compare_csv_columns();
  for (size_t i = 0; i < cols.size(); ++i) s += (i ? "," : "") + cols[i];
  s += "\n";
  for (const auto& m : r.rows) {
    const double lo = m.loop_s.empty() ? NAN : *std::min_element(m.loop_s.begin(), m.loop_s.end());
    const double hi = m.loop_s.empty() ? NAN : *std::max_element(m.loop_s.begin(), m.loop_s.end());
    const std::vector<std::string> f = {
        field(m.mode), field(m.backend), std::to_string(m.particles()), std::to_string(m.steps), num(m.elapsed_s),
        num(m.particle_steps_per_s), num(m.dev.mse), num(m.dev.mse_pre_impact), num(m.dev.max_abs_dev),
        num(m.elapsed_total_s), num(m.ratio_to_double), num(m.ratio_to_double > 0 ? 1 / m.ratio_to_double : NAN),
        num(m.dev.mse_H), num(m.dev.mse_ekin_rel), num(m.dev.mse_xcom), std::to_string(m.dev.n_times),
        std::to_string(m.dev.n_pre_impact), num(m.dev.t_impact), num(lo), num(hi), std::to_string(m.loop_s.size()),
        std::to_string(m.fluid), std::to_string(m.boundary), std::to_string(m.threads), field(m.status),
        field(m.dir)};
    for (size_t i = 0; i < f.size(); ++i) s += (i ? "," : "") + f[i];
    s += "\n";
  }
  write_file_atomic(path, s);
}

std::string compare_report_md(const CompareResult& r, const CaseConfig& cfg, const CompareOptions& opt) {
  std::string s;
  s += fmt::format("# gridsph compare: {}\n\n", cfg.name);
  s += "Laid out like Table 2 of the paper (elapsed time and MSE of the surge front against double).\n\n";
  s += "| | " ;
  for (const auto& m : r.rows) s += m.mode + " | ";
  s += "\n|---|";
  for (size_t i = 0; i < r.rows.size(); ++i) s += "---|";
  s += "\n";
  auto line = [&](const std::string& label, auto&& cell) {
    s += "| " + label + " | ";
    for (const auto& m : r.rows) s += cell(m) + " | ";
    s += "\n";
  };
  const bool ref_is_double = opt.reference_dir.empty();
  line(opt.repeat > 1 ? fmt::format("elapsed time [s] (loop, median of {})", opt.repeat) : "elapsed time [s] (loop)",
       [](const ModeRow& m) { return fixed(m.elapsed_s, 3); });
  line("ratio to double (elapsed)", [](const ModeRow& m) { return fixed(m.ratio_to_double, 3); });
  line("speed-up vs double", [](const ModeRow& m) { return fixed(m.ratio_to_double > 0 ? 1 / m.ratio_to_double : NAN, 3); });
  line("MSE of Z", [&](const ModeRow& m) { return ref_is_double && m.mode == "double" ? std::string("-") : sci(m.dev.mse); });
  line("MSE of Z before impact",
       [&](const ModeRow& m) { return ref_is_double && m.mode == "double" ? std::string("-") : sci(m.dev.mse_pre_impact); });
  line("max abs deviation of Z", [&](const ModeRow& m) { return ref_is_double && m.mode == "double" ? std::string("-") : sci(m.dev.max_abs_dev); });
  line("MSE of H", [&](const ModeRow& m) { return ref_is_double && m.mode == "double" ? std::string("-") : sci(m.dev.mse_H); });
  line("MSE of E_kin (rel. to peak)",
       [&](const ModeRow& m) { return ref_is_double && m.mode == "double" ? std::string("-") : sci(m.dev.mse_ekin_rel); });
  line("MSE of x_com / a", [&](const ModeRow& m) { return ref_is_double && m.mode == "double" ? std::string("-") : sci(m.dev.mse_xcom); });
  line("particle-steps/s", [](const ModeRow& m) { return sci(m.particle_steps_per_s); });
  line("steps", [](const ModeRow& m) { return std::to_string(m.steps); });
  line("status", [](const ModeRow& m) { return m.status; });
  s += "\nThe paper's Table 2 (GTX 480, 2866 particles, 100 s of simulated time): elapsed 60.700 s double, "
       "51.371 s grid, 34.086 s single; MSE - , 0.000073, 0.000509.\n\n";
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
       "; the whole run's time is elapsed_total_s in compare.csv. Ratio = elapsed(mode) / elapsed(double).\n";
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
  return s;
}

CompareResult run_compare(const CaseConfig& cfg_in, const CompareOptions& opt) {
  if (!(cfg_in.gauges.a > 0))
    throw InputError(cfg_in.source, 0, "gauges.a", "", "compare needs the length scale a > 0 (the front Z = x_front/a)");
  if (opt.repeat < 1) throw InputError("--repeat", 0, "--repeat", std::to_string(opt.repeat), "must be >= 1");
  const auto modes = compare_mode_order(opt.modes);
  for (const auto& m : modes) check_mode_represents_case(cfg_in, m);  // before anything runs
  prepare_compare_dir(opt);
  const fs::path out(opt.out_dir);
  {
    nlohmann::json j;
    j["program"] = "gridsph compare";
    j["case"] = cfg_in.name;
    j["source"] = cfg_in.source;
    j["modes"] = modes;
    j["repeat"] = opt.repeat;
    j["reference"] = opt.reference_dir;
    write_file_atomic((out / "compare.json").string(), j.dump(2) + "\n");
  }

  CompareResult res;
  res.a = cfg_in.gauges.a;
  res.x_wall = compare_far_wall_x(cfg_in);
  res.z_impact = res.x_wall / res.a - 0.5;
  for (const auto& m : modes) {
    ModeRow row;
    row.mode = m;
    row.dir = opt.repeat > 1 ? m + "/rep1" : m;
    res.rows.push_back(row);
  }

  bool interrupted = false;
  for (int k = 1; k <= opt.repeat && !interrupted; ++k) {
    for (auto& row : res.rows) {
      CaseConfig cfg = cfg_in;
      cfg.run.precision = row.mode;
      RunOptions ro;
      const std::string rel = opt.repeat > 1 ? fmt::format("{}/rep{}", row.mode, k) : row.mode;
      ro.out_dir = (out / rel).string();
      ro.overwrite = true;
      ro.quiet = true;
      ro.progress_tty = false;
      if (opt.log) opt.log(fmt::format("compare: {} (repeat {}/{}) -> {}", row.mode, k, opt.repeat, ro.out_dir));
      const RunResult rr = run_case(cfg, ro);
      row.loop_s.push_back(rr.wall_loop_s);
      row.total_s.push_back(rr.wall_total_s);
      if (k == 1) {
        row.steps = rr.steps;
        row.fluid = rr.fluid;
        row.boundary = rr.boundary;
        row.backend = rr.backend;
        row.threads = rr.threads;
        row.status = rr.status;
      } else if (rr.status != "completed" && row.status == "completed") {
        row.status = rr.status;
      }
      if (opt.log)
        opt.log(fmt::format("compare: {} {}: {} steps, loop {:.3f} s{}", row.mode, rr.status, rr.steps, rr.wall_loop_s,
                            rr.message.empty() ? "" : " (" + rr.message + ")"));
      if (rr.exit_code == kExitInterrupted) {
        interrupted = true;
        break;
      }
      if (rr.exit_code != kExitCompleted) res.exit_code = kExitFailed;
    }
  }
  if (interrupted) res.exit_code = kExitInterrupted;

  // Times and deviations.
  res.reference = opt.reference_dir.empty() ? (out / res.rows.front().dir).string() : opt.reference_dir;
  const std::string ref_csv = (fs::path(res.reference) / "gauges.csv").string();
  const GaugeSeries ref = gauge_series(read_csv(ref_csv), ref_csv);
  const double t_double = median(res.rows.front().loop_s);
  for (auto& row : res.rows) {
    row.elapsed_s = median(row.loop_s);
    row.elapsed_total_s = median(row.total_s);
    row.particle_steps_per_s = row.elapsed_s > 0 ? double(row.steps) * double(row.particles()) / row.elapsed_s : 0;
    row.ratio_to_double = t_double > 0 ? row.elapsed_s / t_double : NAN;
    const std::string csv = (out / row.dir / "gauges.csv").string();
    try {
      row.dev = compare_series(gauge_series(read_csv(csv), csv), ref, res.a, res.z_impact);
    } catch (const std::runtime_error& e) {
      if (opt.log) opt.log(fmt::format("compare: {}: {}", row.mode, e.what()));
      row.dev.mse = row.dev.mse_pre_impact = row.dev.max_abs_dev = NAN;
      row.dev.mse_H = row.dev.mse_ekin_rel = row.dev.mse_xcom = row.dev.t_impact = NAN;
      if (row.status == "completed") row.status = "not_compared";
    }
  }
  write_compare_csv((out / "compare.csv").string(), res);
  write_file_atomic((out / "report.md").string(), compare_report_md(res, cfg_in, opt));
  return res;
}

}  // namespace gridsph
