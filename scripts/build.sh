#!/usr/bin/env bash
# Configures and builds gridsph in ./build (Release).
#   bash scripts/build.sh            everything: the program, the tests (the emulated CUDA device's
#                                    too) and the micro-benchmarks (scripts/test.sh, CI); the CUDA
#                                    backend where a CUDA device is present and nvcc is found
#   bash scripts/build.sh --program  the gridsph program only (the quick start): no tests, no
#                                    emulated device, no benchmarks; its CUDA backend, as above,
#                                    only where a CUDA device is present (nvidia-smi lists a GPU)
#                                    and nvcc is found (on PATH or in /usr/local/cuda/bin)
# Without a GPU the CUDA code still always compiles where nvcc is found: the test build registers
# device.gpu_carry (tests/CMakeLists.txt), whose nvcc build of the CUDA backend for sm_90 is the
# GPU machine's bundle. Building it a second time here, for a device nobody runs here, was 170
# CPU seconds of every CI run.
# GRIDSPH_CUDA=ON or OFF in the environment decides the CUDA backend in both. Other arguments go to cmake, e.g.
# -DGRIDSPH_VIEW=OFF. Every option is passed each time, so the two kinds can share ./build: the
# program's objects are the same in both and are not rebuilt when switching.
# ccache is used where installed (scripts/install_deps.sh installs it); CCACHE_BASEDIR makes a
# clone in another folder hit the same cache entries.
set -euo pipefail
cd "$(dirname "$0")/.."
program=0
if [ "${1:-}" = "--program" ]; then program=1; shift; fi
[ -x /usr/local/cuda/bin/nvcc ] && export PATH="$PATH:/usr/local/cuda/bin"

have_nvcc=0; command -v nvcc >/dev/null 2>&1 && have_nvcc=1
have_gpu=0
command -v nvidia-smi >/dev/null 2>&1 && nvidia-smi -L 2>/dev/null | grep -q '^GPU ' && have_gpu=1
cuda=${GRIDSPH_CUDA:-}
if [ -z "$cuda" ]; then
  cuda=OFF; [ $have_gpu = 1 ] && [ $have_nvcc = 1 ] && cuda=ON
  if [ $have_gpu = 1 ] && [ $have_nvcc = 0 ]; then
    echo "build: a CUDA device is present but nvcc is not found: building without the CUDA backend" >&2
  fi
  if [ $program = 0 ] && [ $have_gpu = 0 ] && [ $have_nvcc = 1 ]; then
    echo "build: no CUDA device: the CUDA backend is compiled by the test device.gpu_carry (sm_90), not here" >&2
  fi
fi
if [ $program = 1 ]; then
  parts=(-DGRIDSPH_TESTS=OFF -DGRIDSPH_BENCH=OFF -DGRIDSPH_CUDA_EMULATION=OFF)
  targets=(--target gridsph)
  echo "build: the gridsph program (CUDA backend $cuda; the tests: bash scripts/test.sh)" >&2
else
  parts=(-DGRIDSPH_TESTS=ON -DGRIDSPH_BENCH=ON -DGRIDSPH_CUDA_EMULATION=ON)
  targets=()
fi
# The CUDA code's machine code: for this machine's GPU where there is one; where there is none
# (GRIDSPH_CUDA=ON without a GPU), for sm_90 only (the H100/H200 that bench/cuda_bench.sh
# targets): that build is a compile check nobody runs here, and each further architecture is one
# more nvcc pass over every .cu.
# GRIDSPH_CUDA_ARCH overrides it (e.g. "75-virtual;90-real", the CMake default, for a portable
# build).
arch=()
if [ "$cuda" = ON ]; then
  a=${GRIDSPH_CUDA_ARCH:-}
  [ -z "$a" ] && { if [ $have_gpu = 1 ]; then a=native; else a=90-real; fi; }
  arch=(-DCMAKE_CUDA_ARCHITECTURES="$a")
fi
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_CUDA_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$PWD"
fi
t0=$(date +%s.%N)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DGRIDSPH_CUDA="$cuda" "${arch[@]}" "${parts[@]}" \
  "${launcher[@]}" "$@" >/dev/null
t1=$(date +%s.%N)
cmake --build build -j "$(nproc)" "${targets[@]}"
t2=$(date +%s.%N)
awk -v a="$t0" -v b="$t1" -v c="$t2" 'BEGIN { printf "build: configure %.0f s, build %.0f s\n", b-a, c-b }' >&2
