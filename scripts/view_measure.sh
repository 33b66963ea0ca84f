#!/usr/bin/env bash
# Measures what the view costs and reaches (issue 15):
#  1. the solver's speed with and without --view on the default 2D dam break (runs alternated,
#     REPEAT pairs, median steps/s from run.json), and the view's own report of each --view run;
#  2. the frame rate of `gridsph view --screenshot --bench-frames` for the default case and for
#     about 10^6 particles (the dam break at dx = a/700, one frame written with --max-steps 0).
# Without DISPLAY it starts its own Xvfb (Mesa's software renderer). Usage:
#   bash scripts/view_measure.sh [BUILD_DIR] [REPEAT] [THREADS]
set -euo pipefail
BUILD=${1:-build}
REPEAT=${2:-5}
THREADS=${3:-2}
BIN="$BUILD/gridsph"
WORK=$(mktemp -d /tmp/gridsph_view_measure.XXXXXX)
XPID=""
cleanup() { [ -n "$XPID" ] && kill "$XPID" 2>/dev/null || true; rm -rf "$WORK"; }
trap cleanup EXIT
trap "exit 130" INT TERM
if [ -z "${DISPLAY:-}" ]; then
  for n in $(seq 90 189); do
    [ -e /tmp/.X11-unix/X$n ] || [ -e /tmp/.X$n-lock ] && continue
    Xvfb :$n -screen 0 1280x1024x24 -nolisten tcp >/dev/null 2>&1 & XPID=$!
    for _ in $(seq 100); do [ -e /tmp/.X11-unix/X$n ] && break; sleep 0.1; done
    export DISPLAY=:$n LIBGL_ALWAYS_SOFTWARE=1
    break
  done
fi
echo "display $DISPLAY, $(nproc) cores, $THREADS solver threads, $REPEAT pairs of runs"

steps_per_s() {  # run.json -> steps / loop seconds
  /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(j['steps_this_run']/j['wall_time_s']['loop'])" "$1"
}
CASE=(--t-end "${T_END:-0.1}" --threads "$THREADS" --quiet)
plain=() viewed=()
for i in $(seq "$REPEAT"); do
  "$BIN" run --out "$WORK/plain" --overwrite "${CASE[@]}"
  plain+=("$(steps_per_s "$WORK/plain/run.json")")
  "$BIN" run --out "$WORK/viewed" --overwrite --view "${CASE[@]}" 2>"$WORK/view.log"
  viewed+=("$(steps_per_s "$WORK/viewed/run.json")")
  grep "view:" "$WORK/view.log" | sed "s/^/  run $i: /"
done
/usr/bin/python3 - "${plain[*]}" "${viewed[*]}" "${T_END:-0.1}" <<'PY'
import statistics, sys
p = [float(x) for x in sys.argv[1].split()]
v = [float(x) for x in sys.argv[2].split()]
mp, mv = statistics.median(p), statistics.median(v)
print(f"default 2D dam break (3410 particles), t_end {sys.argv[3]} s: without --view {mp:.0f} steps/s, with --view {mv:.0f} steps/s "
      f"(medians of {len(p)}; the solver loses {100 * (1 - mv / mp):.1f} %)")
print("  without:", " ".join(f"{x:.0f}" for x in p))
print("  with:   ", " ".join(f"{x:.0f}" for x in v))
PY

"$BIN" view "$WORK/viewed" --screenshot "$WORK/default.png" --bench-frames 100 2>/dev/null
A=0.05715
"$BIN" run --out "$WORK/big" --set "resolution.dx=$(/usr/bin/python3 -c "print($A/700)")" --max-steps 0 --quiet \
  --threads "$THREADS" 2>/dev/null || true
"$BIN" view "$WORK/big" --screenshot "$WORK/big.png" --bench-frames 10 2>/dev/null
