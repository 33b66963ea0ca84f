#!/usr/bin/env bash
# Origin sweep: the case translated by k * a (a = gauges.a) in every precision mode, each compared
# with the UNTRANSLATED double run (gridsph compare --reference), against the chaos floor.
#
# Usage: scripts/origin_sweep.sh CASE.toml OUT [extra gridsph compare options...]
#   e.g. scripts/origin_sweep.sh cases/dam_break_2d.toml runs/origin --t-end 0.3 --threads 1
# Environment: GRIDSPH (the program; default: the newest build*/gridsph of this repo, else
#   gridsph on PATH), MODES (default double,grid,single,gridf), FACTORS (default
#   "0 1e1 1e2 2e2 5e2 1e3 1e4 1e5"; the first must be 0), ENSEMBLE (perturbed double runs at the
#   origin for the floor band, default 4), PARALLEL (translations run at once after the origin,
#   default 1; with --threads 1, 2 fit two cores), FROM (the plot measures over t > FROM s,
#   default 0: the whole run; see scripts/plot_origin_sweep.py), RUN_TIMEOUT (seconds per
#   translation, default none: on the timeout gridsph gets SIGTERM, records the runs as
#   interrupted, and the sweep goes on).
# The origin (k = 0) runs first: every mode, the floor's ENSEMBLE perturbed double runs (one ulp
# per fluid coordinate) and the precision error; it is the reference of the others, which run
# every mode with --no-floor and --skip-refused: a mode that cannot represent the case that far
# out (exit 2 of a plain run) is recorded as refused, a data point, not an error.
# Writes OUT/origin_<k>/ (one gridsph compare folder per translation), then
# OUT/origin_sweep.csv and OUT/origin_sweep.png (scripts/plot_origin_sweep.py). A run that fails
# far from the origin (instability, particles lost) is recorded and the sweep goes on; the script
# exits 0 if the table was written.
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
MODES=${MODES:-double,grid,single,gridf}
FACTORS=${FACTORS:-0 1e1 1e2 2e2 5e2 1e3 1e4 1e5}
ENSEMBLE=${ENSEMBLE:-4}
PARALLEL=${PARALLEL:-1}
FROM=${FROM:-0}
PY=/usr/bin/python3

read -r A DIM < <("$PY" -c 'import sys,tomllib; c=tomllib.load(open(sys.argv[1],"rb")); print(c["gauges"]["a"], c.get("case",{}).get("dimension",2))' "$CASE") || {
  echo "origin_sweep: cannot read gauges.a from $CASE" >&2; exit 2; }
mkdir -p "$OUT"
LOG="$OUT/origin_sweep.log"
: > "$LOG"
echo "origin_sweep: $GRIDSPH, case $CASE, a = $A m, modes $MODES, factors $FACTORS, ensemble $ENSEMBLE, extra: $*" | tee -a "$LOG"

REF="$OUT/origin_0/double"
# One translation: gridsph compare into OUT/origin_<k>, its exit status into OUT/origin_<k>.rc.
one() {
  local K=$1
  shift
  local X ORIGIN DIR
  X=$("$PY" -c "print(repr(float('$K') * $A))")
  ORIGIN=$("$PY" -c "print('[' + ','.join(['$X'] * $DIM) + ']')")
  DIR="$OUT/origin_$K"
  local ARGS=(compare "$CASE" --modes "$MODES" --out "$DIR" --overwrite --quiet --no-plots --set "case.origin=$ORIGIN")
  if [ "$K" = 0 ]; then
    ARGS+=(--ensemble "$ENSEMBLE")
  else
    ARGS+=(--reference "$REF" --no-floor --skip-refused)
  fi
  echo "origin_sweep: k = $K, origin = $ORIGIN" | tee -a "$LOG"
  if [ -n "${RUN_TIMEOUT:-}" ]; then
    timeout -s TERM -k 60 "$RUN_TIMEOUT" "$GRIDSPH" "${ARGS[@]}" "$@" > "$DIR.log" 2>&1
  else
    "$GRIDSPH" "${ARGS[@]}" "$@" > "$DIR.log" 2>&1
  fi
  local RC=$?
  echo "origin_sweep: k = $K: gridsph exited $RC" | tee -a "$LOG"
  echo "$RC" > "$DIR.rc" 2>/dev/null || true
}

first=1
for K in $FACTORS; do
  if [ $first = 1 ]; then
    if [ "$K" != 0 ]; then
      echo "origin_sweep: the first factor must be 0 (the untranslated reference)" | tee -a "$LOG" >&2
      exit 2
    fi
    one 0 "$@"
    if [ ! -f "$REF/gauges.csv" ]; then
      echo "origin_sweep: no untranslated reference $REF/gauges.csv" | tee -a "$LOG" >&2
      exit 1
    fi
    first=0
    continue
  fi
  while [ "$(jobs -rp | wc -l)" -ge "$PARALLEL" ]; do wait -n; done
  one "$K" "$@" &
done
wait

"$PY" "$HERE/plot_origin_sweep.py" "$OUT" --from "$FROM" | tee -a "$LOG"
