#pragma once
// The CPU backend: OpenMP loops over particles calling the shared per-particle physics of
// core/interaction.hpp and core/integrate.hpp on host structure-of-arrays storage.
#include <memory>
#include <string>

#include "model/solver.hpp"

namespace gridsph {

std::unique_ptr<Solver> make_cpu_solver(const SolverSetup& setup, const std::string& precision);

}  // namespace gridsph
