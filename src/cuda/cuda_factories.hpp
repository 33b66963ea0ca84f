#pragma once
// Per-policy factories of the CUDA backend: each is defined in cuda_solver_impl.cuh and explicitly
// instantiated in its own cuda_solver_<policy>.cu, so the four policies compile in parallel.
#include <memory>

#include "model/solver.hpp"

namespace gridsph::cuda_detail {

template <class P>
std::unique_ptr<Solver> make_cuda_solver_for(const SolverSetup& s);

}  // namespace gridsph::cuda_detail
