#!/usr/bin/env bash
# Configures and builds gridsph in ./build (Release). The CUDA backend is built whenever nvcc is
# found (on PATH or in /usr/local/cuda/bin); pass -DGRIDSPH_CUDA=OFF to skip it.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x /usr/local/cuda/bin/nvcc ] && export PATH="$PATH:/usr/local/cuda/bin"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j "$(nproc)"
