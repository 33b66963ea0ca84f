// The CUDA solver for the double policy (dimensions 1, 2, 3).
#include "cuda/cuda_solver_impl.cuh"

namespace gridsph::cuda_detail {
template std::unique_ptr<Solver> make_cuda_solver_for<DoublePolicy>(const SolverSetup&);
}  // namespace gridsph::cuda_detail
