#pragma once
// The one run-time switch from names to a solver: backend x precision policy x dimension.
#include <memory>
#include <string>

#include "model/solver.hpp"

namespace gridsph {

// backend: "cpu" or "cuda"; precision: one of precision_names() (model/precision_names.hpp).
// Throws std::invalid_argument for an unknown name and BackendUnavailable for cuda without a
// CUDA build or without a device.
std::unique_ptr<Solver> make_solver(const SolverSetup& setup, const std::string& backend,
                                    const std::string& precision);

}  // namespace gridsph
