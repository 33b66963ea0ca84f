#pragma once
// Perturbed double runs for gridsph compare's chaos floor and ensemble (run/compare_run.hpp).
//
// The flow of a dam break amplifies any rounding difference: after about 0.08 s two runs that
// differ in the last bit of anything are as far apart as double and single. The floor is the
// deviation between double and double perturbed by an amount no precision mode would notice;
// a mode at the floor is as accurate as double for that flow.
//
// Perturbations (member k = 1, 2, ... of an ensemble gets a different one of the same kind):
//   ulp    every fluid particle's initial position moved by one ulp (std::nextafter) in each
//          coordinate, up or down by a fixed pseudo-random pattern of (k, particle, axis). The
//          smallest change of double's state there is; single rounds it away (float positions)
//          and so do grid and gridf (float offsets from a cell), so every mode but double would
//          start from bit-identical particles. The tank, the case and the arithmetic stay the
//          same. Injected through a checkpoint at step 0 (the run loop is not changed): the run
//          folder's run.json therefore says resumed = true.
//   shift  the whole case translated by k * 2^-40 m along every axis (exactly representable,
//          about 5e-10 dx at the default dx, far below float's resolution of the positions):
//          the physics is translation-invariant, so what differs is only the rounding of the
//          initial positions and of every later operation in absolute coordinates.
//   none   the ulp run's machinery (the seeded checkpoint) without moving anything: a second
//          double run that must equal the reference bit for bit (floor exactly 0; tests).
#include <string>

#include "model/case_config.hpp"
#include "model/solver_setup.hpp"
#include "run/run_loop.hpp"

namespace gridsph {

enum class PerturbationKind { kNone, kUlp, kShift };

struct Perturbation {
  PerturbationKind kind = PerturbationKind::kUlp;
  int member = 1;  // >= 1
};

// "none", "ulp", "shift"; parse throws InputError naming `flag` for anything else.
const char* perturbation_name(PerturbationKind k);
PerturbationKind parse_perturbation(const std::string& name, const std::string& flag = "--floor-perturbation");

// One line for the report: what the perturbation of member k does.
std::string perturbation_text(const Perturbation& p, const CaseConfig& cfg);

// The translation of the shift kind for member k [m] (k * 2^-40).
double shift_amount(int member);

// The case of member k: for shift, cfg translated by shift_amount(k); otherwise cfg itself.
CaseConfig perturbed_case(const CaseConfig& cfg, const Perturbation& p);

// The ulp perturbation applied to the fluid positions of a setup (none and shift: unchanged).
// Returns the number of coordinates moved.
size_t perturb_setup(SolverSetup& s, const Perturbation& p);

// Runs member p of the case into opt.out_dir (a new run; opt.resume continues one as usual).
// For ulp and none the folder is first seeded: case.toml and a checkpoint at step 0 holding the
// perturbed particles, then run_case continues from it. Exceptions as run_case's.
RunResult run_perturbed(const CaseConfig& cfg, const Perturbation& p, const RunOptions& opt);

}  // namespace gridsph
