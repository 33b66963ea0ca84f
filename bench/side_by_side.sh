#!/usr/bin/env bash
# gridsph against another SPH code on the same machine, in the same minutes: per round, each
# gridsph mode and the other code run back to back (pinned to the same cores, in alternating
# order), at 1 thread and at T threads, and each round gives the ratio of the two. The figures
# are medians over rounds of those per-round ratios, so a machine whose speed drifts from minute
# to minute (cloud vCPUs) moves both sides of a ratio alike.
#
# The other code is run through a command you provide (nothing of it is in this repository):
#   OTHER_2D / OTHER_3D  a command line; it is called with the thread count as its last argument
#                        and must print a line containing "particle_steps_per_s=<number>"
#                        (the layout it runs should match --reference dsph2d / dsph3d: the
#                        DualSPHysics dam breaks of 21,001 and 171,496 particles, cubic spline,
#                        no density diffusion, h = 1.414 dp).
# A layout whose command is not set is skipped.
#
# usage: bench/side_by_side.sh [OUTDIR]      OUTDIR defaults to bench/results (not committed)
# env:   BIN (default build/gridsph), THREADS ("1 2"), MODES ("double single grid gridf"),
#        ROUNDS (5), STEPS2D (1000), STEPS3D (30), GOALS ("single=5 grid=4.5 double=2.5": the
#        per-core goals of docs/performance.md, printed beside the ratios).
set -u
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
OUTDIR=${1:-$ROOT/bench/results}
BIN=${BIN:-$ROOT/build/gridsph}
THREADS=${THREADS:-"1 2"}
MODES=${MODES:-"double single grid gridf"}
ROUNDS=${ROUNDS:-5}
STEPS2D=${STEPS2D:-1000}
STEPS3D=${STEPS3D:-30}
GOALS=${GOALS:-"single=5 grid=4.5 double=2.5"}
command -v taskset >/dev/null || { echo "taskset (util-linux) is needed" >&2; exit 2; }
[ -x "$BIN" ] || { echo "no gridsph binary at $BIN (set BIN)" >&2; exit 2; }
for t in $THREADS; do
  [ "$(nproc)" -ge "$t" ] || { echo "THREADS has $t but only $(nproc) cores" >&2; exit 2; }
done
refs=""
[ -n "${OTHER_2D:-}" ] && refs="$refs dsph2d"
[ -n "${OTHER_3D:-}" ] && refs="$refs dsph3d"
[ -n "$refs" ] || { echo "set OTHER_2D and/or OTHER_3D to the other code's command (see the top of $0)" >&2; exit 2; }
mkdir -p "$OUTDIR"
CSV=$OUTDIR/side_by_side-$(date -u +%Y%m%dT%H%M%SZ).csv
echo "ref,threads,round,code,particle_steps_per_s" >"$CSV"
echo "# $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), commit $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null)"

steps_for() { [ "$1" = dsph3d ] && echo "--steps $STEPS3D --warmup 3" || echo "--steps $STEPS2D --warmup 30"; }

# ours CORES THREADS REF MODE -> particle-steps/s
ours() {
  taskset -c "$1" "$BIN" bench --reference "$3" --precision "$4" --threads "$2" $(steps_for "$3") --json 2>/dev/null |
    tail -n 1 | /usr/bin/python3 -c 'import json,sys; print(json.loads(sys.stdin.read())["particle_steps_per_s"])'
}
# other CORES THREADS REF -> particle-steps/s
other() {
  local cmd
  [ "$3" = dsph3d ] && cmd=$OTHER_3D || cmd=$OTHER_2D
  taskset -c "$1" bash -c "$cmd $2" 2>/dev/null | sed -n 's/.*particle_steps_per_s=\([0-9.eE+-]*\).*/\1/p' | tail -n 1
}

for ref in $refs; do
  for t in $THREADS; do
    cores=$(seq -s, 0 $((t - 1)))
    for round in $(seq 1 "$ROUNDS"); do
      if [ $((round % 2)) -eq 1 ]; then  # the other code first in odd rounds, last in even ones
        echo "$ref,$t,$round,other,$(other "$cores" "$t" "$ref")" >>"$CSV"
      fi
      for mode in $MODES; do echo "$ref,$t,$round,$mode,$(ours "$cores" "$t" "$ref" "$mode")" >>"$CSV"; done
      if [ $((round % 2)) -eq 0 ]; then
        echo "$ref,$t,$round,other,$(other "$cores" "$t" "$ref")" >>"$CSV"
      fi
    done
  done
done

/usr/bin/python3 - "$CSV" "$GOALS" <<'EOF'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
goals = dict(g.split("=") for g in sys.argv[2].split())
def num(s):
    try:
        return float(s)
    except ValueError:
        return None
print("| layout | threads | other code | mode | gridsph | gridsph / other (median of rounds, min-max) | goal |")
print("|---|---|---|---|---|---|---|")
for ref in sorted({r["ref"] for r in rows}):
    for t in sorted({r["threads"] for r in rows if r["ref"] == ref}, key=int):
        sel = [r for r in rows if r["ref"] == ref and r["threads"] == t]
        rounds = sorted({r["round"] for r in sel}, key=int)
        get = lambda rd, code: next((num(r["particle_steps_per_s"]) for r in sel
                                     if r["round"] == rd and r["code"] == code), None)
        others = [get(rd, "other") for rd in rounds if get(rd, "other")]
        if not others:
            print(f"| {ref} | {t} | no figure (did the command print particle_steps_per_s=?) | | | | |")
            continue
        for mode in [m for m in ("double", "single", "grid", "gridf") if any(r["code"] == m for r in sel)]:
            ratios = [get(rd, mode) / get(rd, "other") for rd in rounds if get(rd, mode) and get(rd, "other")]
            ours = [get(rd, mode) for rd in rounds if get(rd, mode)]
            if not ratios:
                continue
            g = goals.get(mode)
            verdict = "-" if g is None else (f"{g} x: met" if statistics.median(ratios) >= float(g) else f"{g} x: not met")
            print(f"| {ref} | {t} | {statistics.median(others)/1e6:.2f} M | {mode} | {statistics.median(ours)/1e6:.2f} M | "
                  f"{statistics.median(ratios):.2f} x ({min(ratios):.2f}-{max(ratios):.2f}) | {verdict} |")
        g = [get(rd, "grid") / get(rd, "single") for rd in rounds if get(rd, "grid") and get(rd, "single")]
        if g:
            print(f"| {ref} | {t} | | grid time / single time | | {1 / statistics.median(g):.2f} | 1.15 |")
EOF
echo "raw figures: $CSV"
