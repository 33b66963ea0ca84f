#!/usr/bin/env bash
# Install what is needed, build everything (with the CUDA backend where nvcc exists), run every
# test, as many at a time as there are cores (the tests are single-threaded but a few; the MPI
# ones run alone). GPU tests skip with a message when no CUDA device is present.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
cd build && ctest --output-on-failure --timeout 1500 -j "$(nproc)"
