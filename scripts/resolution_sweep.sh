#!/usr/bin/env bash
# Resolution sweep: the 2D dam break at dx = a/16, a/32, a/64, against Martin & Moyce (1952):
# front Z and residual height H, mean and max deviation at the experimental T.
#
# Usage: scripts/resolution_sweep.sh OUT [extra gridsph run options...]
#   e.g. scripts/resolution_sweep.sh runs/resolution --t-end 0.3 --threads 2
# Environment: GRIDSPH (the program; default: the newest build*/gridsph of this repo, else
#   gridsph on PATH), CASE (default: cases/dam_break_2d.toml of this repo), DIVS (default
#   "16 32 64": dx = a / DIV), PRECISION (default double), T_SHIFT (default 0: shift of the
#   simulated T before comparing, e.g. 0.2 for the gate opening of the experiment),
#   GRIDSPH_VALIDATION_DIR (the Martin & Moyce CSVs; default <repo>/validation, else
#   ../shared/validation next to the repo).
# Writes OUT/dx_a<DIV>/ (one gridsph run folder each), then OUT/resolution_sweep.csv and
# OUT/resolution_sweep.png (scripts/plot_resolution_sweep.py). A failed run is recorded (a run
# gridsph refused, e.g. a tank that no longer fits the domain at coarse dx, as status exit_<rc>).
set -u
if [ $# -lt 1 ]; then
  sed -n '2,/^set -u/p' "$0" | grep '^#' | sed 's/^# \{0,1\}//'
  exit 2
fi
OUT=$1
shift
HERE=$(cd "$(dirname "$0")" && pwd)
REPO=$(dirname "$HERE")
if [ -z "${GRIDSPH:-}" ]; then
  GRIDSPH=$(ls -t "$REPO"/build*/gridsph 2>/dev/null | head -n 1)
  GRIDSPH=${GRIDSPH:-gridsph}
fi
CASE=${CASE:-$REPO/cases/dam_break_2d.toml}
DIVS=${DIVS:-16 32 64}
PRECISION=${PRECISION:-double}
PY=/usr/bin/python3

A=$("$PY" -c 'import sys,tomllib; print(tomllib.load(open(sys.argv[1],"rb"))["gauges"]["a"])' "$CASE") || {
  echo "resolution_sweep: cannot read gauges.a from $CASE" >&2; exit 2; }
mkdir -p "$OUT"
LOG="$OUT/resolution_sweep.log"
: > "$LOG"
echo "resolution_sweep: $GRIDSPH, case $CASE, a = $A m, a/dx in $DIVS, $PRECISION" | tee -a "$LOG"
for N in $DIVS; do
  DX=$("$PY" -c "print(repr($A / $N))")
  DIR="$OUT/dx_a$N"
  echo "resolution_sweep: dx = a/$N = $DX m -> $DIR" | tee -a "$LOG"
  "$GRIDSPH" run "$CASE" --precision "$PRECISION" --set "resolution.dx=$DX" --out "$DIR" --overwrite --quiet "$@" \
    >> "$LOG" 2>&1
  RC=$?
  echo "resolution_sweep: a/$N: gridsph exited $RC" | tee -a "$LOG"
  echo "$RC" > "$DIR.rc"
done

"$PY" "$HERE/plot_resolution_sweep.py" "$OUT" --t-shift "${T_SHIFT:-0}"
