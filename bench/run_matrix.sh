#!/usr/bin/env bash
# The CPU benchmark matrix of docs/performance.md: `gridsph bench --precision all --json` at
# 2e4, 2e5 and 1e6 particles on the built-in 2D dam break and on cases/dam_break_3d.toml, and the
# two DualSPHysics reference layouts (--reference dsph2d, dsph3d). Every mode (double single
# grid gridf) runs in one process per size, interleaved, so the ratios between modes come from one
# run. The JSON lines go to a CSV and a markdown table (printed at the end).
#
# usage: bench/run_matrix.sh [OUTDIR]          OUTDIR defaults to bench/results (not committed)
# env:   BIN (gridsph binary, default build-bench/gridsph), THREADS (2), LIMIT (seconds per call,
#        600), SIZES ("2e4 2e5 1e6"), DIMS ("2 3"), REFERENCE (1: also the dsph2d/dsph3d runs),
#        MODES (all, or a comma list such as double,grid), OMP_WAIT_POLICY (passive: idle OpenMP
#        threads sleep instead of spinning, which on a shared, oversubscribed machine is many times
#        faster; set OMP_WAIT_POLICY=active on a dedicated one). SIZES="" or DIMS="": none of those.
# SCALING (1): afterwards bench/thread_scaling.sh on the reference layouts (THREADS pinned
# 1-thread runs at once against one THREADS-thread run, and the per-core ratios against
# DualSPHysics), with the runtime's own OpenMP wait policy unless OMP_WAIT_POLICY was set by the
# caller. SCALING=0: not.
# OTHER_2D / OTHER_3D: then also bench/side_by_side.sh, gridsph beside the other code those
# commands run (see that script), at 1 and THREADS threads in the same rounds.
# Steps per size (timed / warm-up): 2e4 100/20, 2e5 20/5, 1e6 5/2 (3D 1e6: 3/1), references
# 100/20 (2D) and 10/3 (3D). Each call is bounded by `timeout $LIMIT`; a call that fails or
# times out is logged and skipped.
set -u
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
OUTDIR=${1:-$ROOT/bench/results}
BIN=${BIN:-$ROOT/build-bench/gridsph}
THREADS=${THREADS:-2}
LIMIT=${LIMIT:-600}
SIZES=${SIZES-"2e4 2e5 1e6"}
DIMS=${DIMS-"2 3"}
REFERENCE=${REFERENCE:-1}
MODES=${MODES:-all}
SCALING=${SCALING:-1}
CASE3D=$ROOT/cases/dam_break_3d.toml
CALLER_WAIT_POLICY=${OMP_WAIT_POLICY:-}
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}

mkdir -p "$OUTDIR"
STAMP=$(date -u +%Y%m%dT%H%M%SZ)
JSONL=$OUTDIR/matrix-$STAMP.jsonl
LOG=$OUTDIR/matrix-$STAMP.log
CSV=$OUTDIR/matrix-$STAMP.csv
MD=$OUTDIR/matrix-$STAMP.md
: >"$JSONL"
: >"$LOG"
COMMIT=$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)
DIRTY=$(git -C "$ROOT" status --porcelain --untracked-files=no 2>/dev/null | grep -q . && echo "+dirty" || true)
echo "# gridsph bench matrix, $STAMP, commit $COMMIT$DIRTY, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), threads $THREADS, OMP_WAIT_POLICY=$OMP_WAIT_POLICY" | tee -a "$LOG"

steps_for() {  # SIZE DIM -> "K W"
  case "$1" in
    2e4) echo "100 20" ;;
    2e5) echo "20 5" ;;
    1e6) if [ "$2" = 3 ]; then echo "3 1"; else echo "5 2"; fi ;;
    *) echo "10 3" ;;
  esac
}

# bench LABEL ARGS...: one gridsph bench call; its last stdout line, tagged, into the JSONL file.
bench() {
  local label=$1
  shift
  local out
  out=$(mktemp)
  local cmd=(timeout "$LIMIT" "$BIN" bench "$@" --precision "$MODES" --threads "$THREADS" --json)
  echo "\$ ${cmd[*]}" | tee -a "$LOG"
  local t0=$SECONDS
  "${cmd[@]}" >"$out" 2>>"$LOG"
  local rc=$?
  cat "$out" >>"$LOG"
  echo "(exit $rc, $((SECONDS - t0)) s)" | tee -a "$LOG"
  if [ $rc -eq 0 ]; then
    tail -n 1 "$out" | python3 -c 'import json,sys; j=json.loads(sys.stdin.read()); j["_label"]=sys.argv[1]; print(json.dumps(j))' "$label" >>"$JSONL"
  fi
  rm -f "$out"
}

for dim in $DIMS; do
  for n in $SIZES; do
    read -r k w < <(steps_for "$n" "$dim")
    if [ "$dim" = 3 ]; then
      bench "3D $n" "$CASE3D" --particles "$n" --steps "$k" --warmup "$w"
    else
      bench "2D $n" --particles "$n" --steps "$k" --warmup "$w"
    fi
  done
done
if [ "$REFERENCE" = 1 ]; then
  bench "dsph2d" --reference dsph2d --steps 100 --warmup 20
  bench "dsph3d" --reference dsph3d --steps 10 --warmup 3
fi

python3 - "$JSONL" "$CSV" "$MD" "$STAMP" "$COMMIT$DIRTY" <<'EOF'
import csv, json, sys
jsonl, csv_path, md_path, stamp, commit = sys.argv[1:]
rows = []
for line in open(jsonl):
    j = json.loads(line)
    modes = j.get("modes", [j])
    rd = j.get("ratio_to_double", {})
    rs = j.get("ratio_to_single", {})
    for m in modes:
        ph = m["phase_seconds"]
        tot = sum(ph.values()) or 1.0
        rows.append({
            "label": j["_label"], "dim": m["dim"], "precision": m["precision"], "threads": m["threads"],
            "particles": m["particles"], "fluid": m["particles_fluid"], "boundary": m["particles_boundary"],
            "dx": m["dx"], "h": m["h"], "steps": m["steps"], "seconds": m["seconds"],
            "steps_per_s": m["steps"] / m["seconds"] if m["seconds"] else 0,
            "particle_steps_per_s": m["particle_steps_per_s"],
            "fluid_particle_steps_per_s": m["fluid_particle_steps_per_s"],
            "search_pct": 100 * ph["search"] / tot, "density_pct": 100 * ph["density"] / tot,
            "forces_pct": 100 * ph["forces"] / tot, "integrate_pct": 100 * ph["integrate"] / tot,
            "bytes_per_particle": m["bytes_per_particle"],
            "time_vs_double": rd.get(m["precision"], ""), "time_vs_single": rs.get(m["precision"], ""),
        })
if not rows:
    print("no results"); sys.exit(1)
with open(csv_path, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
def fr(x):
    return f"{x:.2f}" if isinstance(x, float) else "-"
lines = [f"Measured {stamp}, commit {commit}.", "",
         "| run | mode | particles (fluid + boundary) | steps | s | steps/s | M particle-steps/s | fluid M p-steps/s "
         "| search / density / forces / integrate % | B/particle | time / double | time / single |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    lines.append(f"| {r['label']} | {r['precision']} | {r['particles']:,} ({r['fluid']:,} + {r['boundary']:,}) "
                 f"| {r['steps']} | {r['seconds']:.3f} | {r['steps_per_s']:.2f} | {r['particle_steps_per_s']/1e6:.3f} "
                 f"| {r['fluid_particle_steps_per_s']/1e6:.3f} "
                 f"| {r['search_pct']:.0f} / {r['density_pct']:.0f} / {r['forces_pct']:.0f} / {r['integrate_pct']:.0f} "
                 f"| {r['bytes_per_particle']:.1f} | {fr(r['time_vs_double'])} | {fr(r['time_vs_single'])} |")
open(md_path, "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
EOF
echo "# results: $CSV, $MD (log $LOG)"
if [ "$SCALING" = 1 ]; then
  echo "# threads against independent runs, and per core (bench/thread_scaling.sh)"
  [ "$MODES" = all ] && SCALING_MODES="double single grid gridf" || SCALING_MODES=${MODES//,/ }
  if [ -n "$CALLER_WAIT_POLICY" ]; then export OMP_WAIT_POLICY=$CALLER_WAIT_POLICY; else unset OMP_WAIT_POLICY; fi
  BIN="$BIN" THREADS="$THREADS" MODES="$SCALING_MODES" bash "$ROOT/bench/thread_scaling.sh" "$OUTDIR"
fi
if [ -n "${OTHER_2D:-}${OTHER_3D:-}" ]; then
  echo "# side by side with the other code of OTHER_2D / OTHER_3D (bench/side_by_side.sh)"
  [ "$MODES" = all ] && SBS_MODES="double single grid gridf" || SBS_MODES=${MODES//,/ }
  [ "$THREADS" = 1 ] && SBS_THREADS=1 || SBS_THREADS="1 $THREADS"
  BIN="$BIN" MODES="$SBS_MODES" THREADS="$SBS_THREADS" bash "$ROOT/bench/side_by_side.sh" "$OUTDIR"
fi
