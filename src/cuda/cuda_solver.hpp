#pragma once
// The CUDA backend, seen from host code: only host-callable declarations (no CUDA headers), so
// make_solver.cpp and the tests include it with the host compiler. Kernels live in the .cu files.
// Three libraries define these functions, and a program links exactly one of them: the real
// backend (gridsph_cuda, built by nvcc), the same sources compiled as C++ against the emulated
// device (gridsph_cuda_emu, for tests only), or, in a build without CUDA, the stand-in
// cuda_unavailable.cpp whose factory throws BackendUnavailable.
#include <memory>
#include <string>

#include "model/solver.hpp"

namespace gridsph {

// True when the CUDA runtime finds at least one usable device. Any error from the first runtime
// call (no driver, driver too old, no device) means "no device"; `why` then gets the runtime's
// message. Never throws.
bool cuda_device_available(std::string* why = nullptr);

// The name of the current device ("NVIDIA H100 80GB HBM3", or the emulated device's name).
std::string cuda_device_name();

// The CUDA solver for `precision` (precision_names()) and setup.dim 1, 2 or 3.
// Throws BackendUnavailable when no device is present, std::invalid_argument for an unknown
// precision or dimension.
std::unique_ptr<Solver> make_cuda_solver(const SolverSetup& setup, const std::string& precision);

}  // namespace gridsph
