#!/usr/bin/env bash
# Origin sweep: the case translated by k * a (k = 0, 1e2, 1e3, 1e4, 1e5; a = gauges.a) in every
# precision mode, each compared with the UNTRANSLATED double run (gridsph compare --reference).
#
# Usage: scripts/origin_sweep.sh CASE.toml OUT [extra gridsph compare options...]
#   e.g. scripts/origin_sweep.sh cases/dam_break_2d.toml runs/origin --t-end 0.3 --threads 2
# Environment: GRIDSPH (the program; default: the newest build*/gridsph of this repo, else
#   gridsph on PATH), MODES (default double,grid,single), FACTORS (default "0 1e2 1e3 1e4 1e5"),
#   RUN_TIMEOUT (seconds per translation, default none: far out, single can shrink its time step
#   until it crawls; on the timeout gridsph gets SIGTERM, records the run as interrupted in
#   run.json and compare.csv, and the sweep goes on).
# Writes OUT/origin_<k>/ (one gridsph compare folder per translation; origin_0 holds the
# reference), then OUT/origin_sweep.csv and OUT/origin_sweep.png (scripts/plot_origin_sweep.py).
# A run that fails far from the origin (instability, a particle lost: status in run.json and
# compare.csv) is recorded and the sweep goes on; the script exits 0 if the table was written.
set -u
if [ $# -lt 2 ]; then
  sed -n '2,/^set -u/p' "$0" | grep '^#' | sed 's/^# \{0,1\}//'
  exit 2
fi
CASE=$1
OUT=$2
shift 2
HERE=$(cd "$(dirname "$0")" && pwd)
REPO=$(dirname "$HERE")
if [ -z "${GRIDSPH:-}" ]; then
  GRIDSPH=$(ls -t "$REPO"/build*/gridsph 2>/dev/null | head -n 1)  # the newest build
  GRIDSPH=${GRIDSPH:-gridsph}
fi
MODES=${MODES:-double,grid,single}
FACTORS=${FACTORS:-0 1e2 1e3 1e4 1e5}
PY=/usr/bin/python3

read -r A DIM < <("$PY" -c 'import sys,tomllib; c=tomllib.load(open(sys.argv[1],"rb")); print(c["gauges"]["a"], c.get("case",{}).get("dimension",2))' "$CASE") || {
  echo "origin_sweep: cannot read gauges.a from $CASE" >&2; exit 2; }
mkdir -p "$OUT"
LOG="$OUT/origin_sweep.log"
: > "$LOG"
echo "origin_sweep: $GRIDSPH, case $CASE, a = $A m, modes $MODES, factors $FACTORS" | tee -a "$LOG"

REF="$OUT/origin_0/double"
for K in $FACTORS; do
  X=$("$PY" -c "print(repr(float('$K') * $A))")
  ORIGIN=$("$PY" -c "print('[' + ','.join(['$X'] * $DIM) + ']')")
  DIR="$OUT/origin_$K"
  ARGS=(compare "$CASE" --modes "$MODES" --out "$DIR" --overwrite --quiet --no-plots --set "case.origin=$ORIGIN")
  if [ "$K" != 0 ]; then
    if [ ! -f "$REF/gauges.csv" ]; then
      echo "origin_sweep: no untranslated reference $REF/gauges.csv (the first factor must be 0)" | tee -a "$LOG" >&2
      exit 1
    fi
    ARGS+=(--reference "$REF")
  fi
  echo "origin_sweep: k = $K, origin = $ORIGIN" | tee -a "$LOG"
  if [ -n "${RUN_TIMEOUT:-}" ]; then
    timeout -s TERM -k 60 "$RUN_TIMEOUT" "$GRIDSPH" "${ARGS[@]}" "$@" >> "$LOG" 2>&1
  else
    "$GRIDSPH" "${ARGS[@]}" "$@" >> "$LOG" 2>&1
  fi
  RC=$?
  echo "origin_sweep: k = $K: gridsph exited $RC" | tee -a "$LOG"
  echo "$RC" > "$DIR.rc" 2>/dev/null || true
done

"$PY" "$HERE/plot_origin_sweep.py" "$OUT"
