#!/usr/bin/env bash
# Quick start: install what the program needs, build the gridsph program (only it: the tests are
# scripts/test.sh), and run the default 2D dam break (the paper's case) into runs/dam_break_2d.
# Open runs/dam_break_2d/frames.pvd in ParaView. The CUDA backend is built too where a CUDA
# device is present, or with GRIDSPH_CUDA=ON (scripts/build.sh). Prints the time of each part.
set -euo pipefail
cd "$(dirname "$0")/.."
now() { date +%s.%N; }
t0=$(now)
bash scripts/install_deps.sh --program
t1=$(now)
bash scripts/build.sh --program
t2=$(now)
./build/gridsph run --out runs/dam_break_2d --overwrite
t3=$(now)
awk -v a="$t0" -v b="$t1" -v c="$t2" -v d="$t3" 'BEGIN {
  printf "quickstart: packages %.0f s, configure + build %.0f s, run %.0f s, in all %.0f s\n", b-a, c-b, d-c, d-a }' >&2
