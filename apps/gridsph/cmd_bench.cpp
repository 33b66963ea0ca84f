// gridsph bench [CASE.toml] [options]: steps per second of a case scaled to N particles.
#include <fmt/format.h>

#include <sstream>

#include "case/case_reader.hpp"
#include "case/reference_cases.hpp"
#include "case/input_error.hpp"
#include "commands.hpp"
#include "option_checks.hpp"
#include "parallel.hpp"
#include "model/precision_names.hpp"
#include "run/bench_runner.hpp"

namespace gridsph::app {

namespace {
struct BenchArgs {
  std::string case_path, precision, reference;
  CommonRunOptions common;  // backend and threads (precision is a list here)
  std::optional<double> particles, h_factor;
  std::optional<int> steps, warmup;
  bool json = false;
  std::vector<std::string> sets;
  std::string scheme;  // --scheme: the preset
};

std::vector<std::string> split_modes(const std::string& s) {
  if (s.empty()) return {};
  if (s == "all") return precision_names();
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string m; std::getline(ss, m, ',');)
    if (!m.empty()) out.push_back(m);
  return out;
}
}  // namespace

void add_bench_command(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  auto* cmd = app.add_subcommand("bench", "Time the solver's steps on a case scaled to a particle count");
  cmd->add_option("case", a->case_path, "Case file (TOML); omitted: the built-in 2D dam break");
  cmd->add_option("--reference", a->reference,
                  "Instead of a case: the DualSPHysics reference layout dsph2d (21k particles) or dsph3d (171k)");
  cmd->add_option("--particles,-n", a->particles,
                  "About this many particles (fluid + boundary), by scaling resolution.dx; omitted: the case's dx");
  cmd->add_option("--precision,-p", a->precision, "double | single | grid | gridf | all (or a comma list)");
  cmd->add_option("--backend,-b", a->common.backend, "cpu | cuda (overrides run.backend)");
  cmd->add_option("--threads,-j", a->common.threads, "OpenMP threads (overrides run.threads; 0: all)");
  cmd->add_option("--steps,-k", a->steps, "Timed steps (default 100, fewer above 3e5 particles)");
  cmd->add_option("--warmup,-w", a->warmup, "Untimed steps first (default 20, fewer above 3e5 particles)");
  cmd->add_option("--h-factor", a->h_factor, "h = F dx (overrides resolution.h_factor; DualSPHysics: 1.414)");
  cmd->add_option("--scheme", a->scheme, "paper | modern: the [scheme] preset (the same as --set scheme.preset=...)");
  cmd->add_option("--set", a->sets, "Override a case key, e.g. --set physics.alpha=0.5 (repeatable)");
  cmd->add_flag("--json", a->json, "Also print one JSON object on the last line of stdout");
  cmd->callback([a] {
    a->common.check();
    check_positive("--particles", a->particles);
    check_positive("--h-factor", a->h_factor);  // its range is the case key's, checked by the reader
    check_at_least("--steps", a->steps, 1);
    check_at_least("--warmup", a->warmup, 0);
    if (!a->precision.empty() && a->precision != "all")
      for (const auto& m : split_modes(a->precision)) check_mode("--precision", m);
    std::vector<std::string> sets = a->sets;
    if (!a->scheme.empty()) sets.insert(sets.begin(), "scheme.preset=" + a->scheme);
    if (a->h_factor) sets.push_back(fmt::format("resolution.h_factor={:.17g}", *a->h_factor));
    a->common.add_sets(sets);
    CaseLoader load;
    if (!a->reference.empty()) {
      if (!a->case_path.empty())
        throw InputError(a->case_path, 0, "--reference", a->reference, "give either a case file or --reference");
      load = case_text_loader(reference_case_toml(a->reference), "<reference " + a->reference + ">", sets);
    } else {
      load = case_loader(a->case_path, sets);
    }
    CaseConfig cfg = load({});

    BenchOptions opt;
    opt.precisions = split_modes(a->precision);
    opt.steps = a->steps.value_or(-1);
    opt.warmup = a->warmup.value_or(-1);
    int builds = 0;
    if (a->particles) {
      ScaledCase sc = scale_case_to_particles(load, *a->particles);
      cfg = sc.cfg;
      builds = sc.builds;
    }
    // Under mpirun every rank runs this (the case and its scaling are the same everywhere) and
    // times its share; the root prints the totals and the per-rank table.
    RunGroup& group = run_group();
    const auto results = run_bench(cfg, opt, group);
    if (!group.root()) return;
    if (a->particles)
      fmt::print("requested   {:.0f} particles: dx scaled from the case's in {} particle builds\n", *a->particles,
                 builds);
    for (const auto& r : results) fmt::print("{}", format_bench(r));
    if (results.size() > 1) fmt::print("ratios (measured in this one run, interleaved)\n{}", format_ratios(results));
    if (a->json) fmt::print("{}\n", bench_json_all(results).dump());
  });
}

}  // namespace gridsph::app
