#!/usr/bin/env bash
# Quick start: install what is needed, build, and run the default 2D dam break (the paper's case)
# into runs/dam_break_2d. Open runs/dam_break_2d/frames.pvd in ParaView.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
./build/gridsph run --out runs/dam_break_2d --overwrite
