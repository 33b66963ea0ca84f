#include "run/perturbation.hpp"

#include "model/run_group.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "case/case_reader.hpp"
#include "case/input_error.hpp"
#include "case/particle_builder.hpp"
#include "io/atomic_file.hpp"
#include "run/checkpoint_file.hpp"
#include "run/make_solver.hpp"
#include "run/output_folder.hpp"

namespace fs = std::filesystem;

namespace gridsph {
namespace {

// splitmix64: a fixed, platform-independent bit pattern for the directions of the ulp moves.
uint64_t mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

const char* perturbation_name(PerturbationKind k) {
  switch (k) {
    case PerturbationKind::kNone: return "none";
    case PerturbationKind::kUlp: return "ulp";
    case PerturbationKind::kShift: return "shift";
  }
  return "?";
}

PerturbationKind parse_perturbation(const std::string& name, const std::string& flag) {
  if (name == "ulp") return PerturbationKind::kUlp;
  if (name == "shift") return PerturbationKind::kShift;
  if (name == "none") return PerturbationKind::kNone;
  throw InputError("command line", 0, flag, name, "unknown perturbation (expected ulp, shift or none)");
}

double shift_amount(int member) { return double(member) * 1e-9; }

std::string perturbation_text(const Perturbation& p, const CaseConfig& cfg) {
  const double a_ref = cfg.gauges.a > 0 ? cfg.gauges.a : cfg.dx;
  switch (p.kind) {
    case PerturbationKind::kUlp:
      return fmt::format("every fluid particle's initial position moved by one ulp per coordinate (about {:.1e} dx "
                         "at x = a), up or down by a fixed pattern of member {}",
                         (std::nextafter(a_ref, 2 * a_ref) - a_ref) / cfg.dx, p.member);
    case PerturbationKind::kShift:
      return fmt::format("the case translated by {} x 2^-40 m = {:.3e} m along every axis ({:.1e} dx)", p.member,
                         shift_amount(p.member), shift_amount(p.member) / cfg.dx);
    case PerturbationKind::kNone:
      return "nothing moved (a second double run through the same seeded checkpoint: must equal double bit for bit)";
  }
  return "";
}

CaseConfig perturbed_case(const CaseConfig& cfg, const Perturbation& p) {
  CaseConfig c = cfg;
  if (p.kind == PerturbationKind::kShift)
    for (int d = 0; d < c.dim; ++d) c.origin[size_t(d)] += shift_amount(p.member);
  return c;
}

size_t perturb_setup(SolverSetup& s, const Perturbation& p) {
  if (p.kind != PerturbationKind::kUlp) return 0;
  const double inf = std::numeric_limits<double>::infinity();
  const uint64_t seed = mix(uint64_t(p.member) * 0x100000001B3ull);
  for (size_t i = 0; i < s.fluid_pos.size(); ++i) {
    const bool up = mix(seed ^ uint64_t(i)) & 1u;
    s.fluid_pos[i] = std::nextafter(s.fluid_pos[i], up ? inf : -inf);
  }
  return s.fluid_pos.size();
}

RunResult run_perturbed(const CaseConfig& cfg_in, const Perturbation& p, const RunOptions& opt_in) {
  const CaseConfig cfg = perturbed_case(cfg_in, p);
  if (opt_in.resume || p.kind == PerturbationKind::kShift) return run_case(cfg, opt_in);
  // Seed the folder: the case and a checkpoint at step 0 with the perturbed particles.
  prepare_output_folder(opt_in.out_dir, opt_in.overwrite, false);
  const fs::path dir(opt_in.out_dir);
  write_file_atomic((dir / "case.toml").string(), write_case_toml(cfg));
  {
    SolverSetup setup = build_setup(cfg);
    perturb_setup(setup, p);
    auto solver = make_solver(setup, cfg.run.backend, cfg.run.precision);
    SingleProcess single;
    write_checkpoint((dir / "checkpoint.bin").string(), *solver, LoopState{}, single);
  }
  RunOptions opt = opt_in;
  opt.resume = true;
  return run_case(cfg, opt);
}

}  // namespace gridsph
