#!/usr/bin/env bash
# How much of its cores a T-thread run uses: T independent 1-thread runs, each pinned to its own
# core and started at the same time, against one T-thread run on the same cores, per reference
# layout and mode. On a machine whose cores differ in speed (cloud vCPUs: neighbours, frequency,
# SMT) the sum of the independent runs is what the cores can give; the T-thread run's share of it
# is the figure of docs/performance.md ("threads: at least 90 % of the independent sum").
# Also the pinned 1-thread figure of each core alone (per-core speed), and the per-core ratios
# against DualSPHysics' figures: by default those measured side by side on a machine of this
# kind when the threads issue was filed (DualSPHysics 5.4 CPU, -march=native -ffast-math, its 2D
# dam break of 21,001 and 3D of 171,496 particles, in particle-steps/s); set DSPH_2D_1T,
# DSPH_2D_2T, DSPH_3D_2T to figures measured on the machine at hand.
#
# usage: bench/thread_scaling.sh [OUTDIR]     OUTDIR defaults to bench/results (not committed)
# env:   BIN (gridsph, default build/gridsph), THREADS (2), REFS ("dsph2d dsph3d"),
#        MODES ("double single grid gridf"), ROUNDS (3: the figures are medians over rounds,
#        the runs of a round back to back so that they see the same machine), STEPS2D (1000) and
#        STEPS3D (30) timed steps per run (about 2-3 s each), OMP_WAIT_POLICY (unset: the
#        runtime's default, which spins a while before it sleeps; passive costs 2D runs at 2
#        threads about 10 %, docs/performance.md).
set -u
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
OUTDIR=${1:-$ROOT/bench/results}
BIN=${BIN:-$ROOT/build/gridsph}
THREADS=${THREADS:-2}
REFS=${REFS:-"dsph2d dsph3d"}
MODES=${MODES:-"double single grid gridf"}
ROUNDS=${ROUNDS:-3}
DSPH_2D_1T=${DSPH_2D_1T:-2.04e6}  # the middle of the 1.90-2.17 M measured
DSPH_2D_2T=${DSPH_2D_2T:-3.75e6}  # 3.56-3.93 M
DSPH_3D_2T=${DSPH_3D_2T:-0.69e6}
[ -n "${OMP_WAIT_POLICY:-}" ] && export OMP_WAIT_POLICY
command -v taskset >/dev/null || { echo "taskset (util-linux) is needed" >&2; exit 2; }
[ "$(nproc)" -ge "$THREADS" ] || { echo "THREADS=$THREADS but only $(nproc) cores" >&2; exit 2; }
mkdir -p "$OUTDIR"
STAMP=$(date -u +%Y%m%dT%H%M%SZ)
CSV=$OUTDIR/thread_scaling-$STAMP.csv
echo "ref,mode,round,kind,core,particle_steps_per_s" >"$CSV"
echo "# $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), threads $THREADS, OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-unset}, commit $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null)"

STEPS2D=${STEPS2D:-1000}
STEPS3D=${STEPS3D:-30}
steps_for() { [ "$1" = dsph3d ] && echo "--steps $STEPS3D --warmup 3" || echo "--steps $STEPS2D --warmup 30"; }

# one_bench CORES THREADS REF MODE -> particle-steps/s on stdout
one_bench() {
  taskset -c "$1" "$BIN" bench --reference "$3" --precision "$4" --threads "$2" $(steps_for "$3") --json 2>/dev/null |
    tail -n 1 | /usr/bin/python3 -c 'import json,sys; print(json.loads(sys.stdin.read())["particle_steps_per_s"])'
}

cores=$(seq -s, 0 $((THREADS - 1)))
for ref in $REFS; do
  for mode in $MODES; do
    for round in $(seq 1 "$ROUNDS"); do
      for c in $(seq 0 $((THREADS - 1))); do  # each core alone
        echo "$ref,$mode,$round,alone,$c,$(one_bench "$c" 1 "$ref" "$mode")" >>"$CSV"
      done
      tmp=$(mktemp -d)
      for c in $(seq 0 $((THREADS - 1))); do  # all cores at once, one 1-thread run each
        one_bench "$c" 1 "$ref" "$mode" >"$tmp/$c" &
      done
      wait
      for c in $(seq 0 $((THREADS - 1))); do echo "$ref,$mode,$round,together,$c,$(cat "$tmp/$c")" >>"$CSV"; done
      rm -rf "$tmp"
      echo "$ref,$mode,$round,threads,0-$((THREADS - 1)),$(one_bench "$cores" "$THREADS" "$ref" "$mode")" >>"$CSV"
    done
  done
done

/usr/bin/python3 - "$CSV" "$THREADS" "$DSPH_2D_1T" "$DSPH_2D_2T" "$DSPH_3D_2T" <<'EOF'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
T = int(sys.argv[2])
dsph = {("dsph2d", 1): float(sys.argv[3]), ("dsph2d", 2): float(sys.argv[4]), ("dsph3d", 2): float(sys.argv[5])}
print(f"| layout | mode | 1 thread, core 0 alone | sum of {T} pinned 1-thread runs at once | one {T}-thread run | "
      f"{T}-thread / sum | {T}-thread / 1 thread |")
print("|---|---|---|---|---|---|---|")
keys = sorted({(r["ref"], r["mode"]) for r in rows}, key=lambda k: (k[0], k[1]))
per_core = {}
for ref, mode in keys:
    sel = [r for r in rows if r["ref"] == ref and r["mode"] == mode]
    rounds = sorted({r["round"] for r in sel})
    def med(f):
        return statistics.median(f(rd) for rd in rounds)
    v = lambda rd, kind, core=None: [float(r["particle_steps_per_s"]) for r in sel
                                      if r["round"] == rd and r["kind"] == kind and (core is None or r["core"] == core)]
    alone0 = med(lambda rd: v(rd, "alone", "0")[0])
    together = med(lambda rd: sum(v(rd, "together")))
    threads = med(lambda rd: v(rd, "threads")[0])
    share = med(lambda rd: v(rd, "threads")[0] / sum(v(rd, "together")))
    speedup = med(lambda rd: v(rd, "threads")[0] / v(rd, "alone", "0")[0])
    print(f"| {ref} | {mode} | {alone0/1e6:.2f} M | {together/1e6:.2f} M | {threads/1e6:.2f} M | {share:.2f} | {speedup:.2f} |")
    per_core[(ref, mode)] = (med(lambda rd: max(v(rd, "alone"))), threads)
print()
print("Per core against DualSPHysics (its figures: DSPH_2D_1T, DSPH_2D_2T, DSPH_3D_2T), and grid's time over single's:")
print()
print(f"| layout | mode | 1 thread (faster core alone) / DualSPHysics 1 thread | {T} threads / DualSPHysics {T} threads |")
print("|---|---|---|---|")
for (ref, mode), (one, many) in sorted(per_core.items()):
    r1 = f"{one / dsph[(ref, 1)]:.2f} x" if (ref, 1) in dsph else "-"
    rT = f"{many / dsph[(ref, T)]:.2f} x" if (ref, T) in dsph else "-"
    print(f"| {ref} | {mode} | {r1} | {rT} |")
for ref in sorted({k[0] for k in per_core}):
    if (ref, "grid") in per_core and (ref, "single") in per_core:
        g, s1 = per_core[(ref, "grid")], per_core[(ref, "single")]
        print(f"\n{ref}: grid time / single time = {s1[0] / g[0]:.2f} (1 thread), {s1[1] / g[1]:.2f} ({T} threads)")
EOF
echo "raw figures: $CSV"
