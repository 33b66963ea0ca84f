#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer over the emulated CUDA device's tests and the
# short tests of both backends (CI runs it after scripts/test.sh). Builds ./build-sanitize
# (-O1 -g1, GRIDSPH_SANITIZE=ON) without the nvcc backend, the view, MPI, HDF5 or the benchmarks, and
# runs the subset below; extra arguments go to ctest (e.g. -R CudaEmu). The build is most of its
# time (about 15 CPU minutes), the tests about 8 CPU minutes. Any report fails the run.
#
# The emulated device keeps its page protection on (GRIDSPH_EMU_PROTECT unset) and ASan keeps
# its own SIGSEGV handler (handle_segv stays on; no handle_segv=0): ASan installs its handler
# at start-up, the emulation installs its own with the first cudaMalloc and chains every fault
# that is not about device memory to ASan's (src/cuda/emu/signal.cpp), so both reports work.
# ASan reads no shadow for the device's mmap'ed pages (it only tracks malloc memory), so the
# mprotect'ed pages do not confuse it; the emulation's host-pointer scan skips ASan's shadow
# (src/cuda/emu/host_maps.cpp). handle_segv=0 would be wrong: a wild access would then die
# without ASan's report (CudaEmuDeathTest.OtherFaultsReachThePreviousHandler checks the report).
# GRIDSPH_EMU_PROTECT=0 would only lose the host-access check; the tests pass with it on.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh

# Debug with -O1 -g1 in place of -O0 -g: asserts on, runs fast enough, and the line tables that the
# reports' stack traces need; full -g made the build ~45% slower (measured on src/cpu/cpu_solver.cpp)
# for nothing the reports use.
# ccache as in scripts/build.sh; a clone in another folder shares its entries (CCACHE_BASEDIR), and
# with -g1 that also needs CCACHE_NOHASHDIR: the object's debug info then names the folder that
# compiled it first, which only the reports' file paths show (the sources are the same by hash).
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
fi
t0=$(date +%s)
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DGRIDSPH_SANITIZE=ON -DGRIDSPH_CUDA=OFF -DGRIDSPH_VIEW=OFF -DGRIDSPH_MPI=OFF -DGRIDSPH_HDF5=OFF -DGRIDSPH_PYTHON=OFF -DGRIDSPH_BENCH=OFF \
  "${launcher[@]}" >/dev/null
# Only the test programs (the CLI tests need the program too: a dependency of gridsph_tests).
cmake --build build-sanitize -j "$(nproc)" --target gridsph_tests gridsph_tests_emu gridsph_emu_runtime_tests
echo "sanitize: configure and build $(( $(date +%s) - t0 )) s" >&2

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# The subset: every emulated CUDA test but the long physics runs (thousands of steps; the walls' leak
# and still-water runs took 440 s and 100 s each here, against a 600 s limit; the mesh tank's dam
# breaks, four modes on each backend, are of that kind), the emulated device's own tests (CudaEmu*), and the CPU backend's and the units' tests but the long
# runs and the Python ones (they test the program's output, not memory safety). The nvcc compile
# checks (CudaEmu*Nvcc) build nothing of ours with the sanitizers.
# Of the emulated device's tests that run in each precision mode, only double and gridf: the
# storage types are double and float, gridf adds the cell-index arrays of grid (whose velocity is
# double, as double's), so single and grid add no memory access pattern the two do not have; they
# were 255 of the subset's 907 CPU seconds. Every mode runs without the sanitizers in scripts/test.sh.
modes='^emu\..*/Cuda_(single|grid)_'
long='MartinMoyce|HydrostaticTankStaysAtRest|DamBreakThroughWallImpact|SchemeStillWater|DynamicWallsLeak|DynamicWallsStill|PeriodicFlows|StillWaterInAPeriodicChannel|MeasuresValidation|MeshTankLeak|MeshTank.FlowsLikeTheBoxTank'
cd build-sanitize
ctest --output-on-failure --timeout 600 -j "$(nproc)" -E "($long)|^py\.|Nvcc|$modes" "$@"
