// gridsph bench [CASE.toml] [options]: steps per second of a case scaled to N particles.
#include <fmt/format.h>

#include <sstream>

#include "case/case_reader.hpp"
#include "case/reference_cases.hpp"
#include "case/input_error.hpp"
#include "commands.hpp"
#include "model/precision_names.hpp"
#include "run/bench_runner.hpp"

namespace gridsph::app {

namespace {
struct BenchArgs {
  std::string case_path, precision, backend, reference;
  double particles = 0, h_factor = 0;
  int threads = -1, steps = -1, warmup = -1;
  bool json = false;
  std::vector<std::string> sets;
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
  cmd->add_option("--backend,-b", a->backend, "cpu | cuda (overrides run.backend)");
  cmd->add_option("--threads,-j", a->threads, "OpenMP threads (overrides run.threads; 0: all)");
  cmd->add_option("--steps,-k", a->steps, "Timed steps (default 100, fewer above 3e5 particles)");
  cmd->add_option("--warmup,-w", a->warmup, "Untimed steps first (default 20, fewer above 3e5 particles)");
  cmd->add_option("--h-factor", a->h_factor, "h = F dx (overrides resolution.h_factor; DualSPHysics: 1.414)");
  cmd->add_option("--set", a->sets, "Override a case key, e.g. --set physics.alpha=0.5 (repeatable)");
  cmd->add_flag("--json", a->json, "Also print one JSON object on the last line of stdout");
  cmd->callback([a] {
    std::vector<std::string> sets = a->sets;
    if (a->h_factor > 0) sets.push_back(fmt::format("resolution.h_factor={:.17g}", a->h_factor));
    if (!a->backend.empty()) sets.push_back("run.backend=\"" + a->backend + "\"");
    if (a->threads >= 0) sets.push_back(fmt::format("run.threads={}", a->threads));
    CaseLoader load;
    if (!a->reference.empty()) {
      if (!a->case_path.empty())
        throw InputError(a->case_path, 0, "--reference", a->reference, "give either a case file or --reference");
      load = case_text_loader(reference_case_toml(a->reference), "<reference " + a->reference + ">", sets);
    } else {
      load = case_loader(a->case_path, sets);
    }
    CaseConfig cfg = load({});
    if (a->steps == 0 || a->steps < -1) throw std::invalid_argument("--steps must be at least 1");
    if (a->warmup < -1) throw std::invalid_argument("--warmup must not be negative");

    BenchOptions opt;
    opt.precisions = split_modes(a->precision);
    opt.steps = a->steps;
    opt.warmup = a->warmup;
    int builds = 0;
    if (a->particles > 0) {
      ScaledCase sc = scale_case_to_particles(load, a->particles);
      cfg = sc.cfg;
      builds = sc.builds;
    }
    const auto results = run_bench(cfg, opt);
    if (a->particles > 0)
      fmt::print("requested   {:.0f} particles: dx scaled from the case's in {} particle builds\n", a->particles,
                 builds);
    for (const auto& r : results) fmt::print("{}", format_bench(r));
    if (results.size() > 1) fmt::print("ratios (measured in this one run, interleaved)\n{}", format_ratios(results));
    if (a->json) fmt::print("{}\n", bench_json_all(results).dump());
  });
}

}  // namespace gridsph::app
