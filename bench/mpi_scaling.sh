#!/usr/bin/env bash
# The measurements of docs/scaling.md: `gridsph bench --json` on the DualSPHysics reference
# layouts (dsph2d, dsph3d) in one process and under `mpirun -np 2`, the halo and bytes per step
# at `-np 4` (oversubscribed on a small machine: only the communication volume is meaningful
# there), and optionally a 3D case of about 1e6 particles per rank. Each configuration is run
# REPEAT times (the machine may be shared); every JSON line goes to OUTDIR/mpi_scaling.jsonl with
# a label, and a table of medians is printed at the end.
#
# usage: bench/mpi_scaling.sh [OUTDIR]       OUTDIR defaults to bench/results (not committed)
# env:   BIN (default build/gridsph), MPIEXEC (mpirun), REPEAT (3), MODES (double,grid),
#        BIG (1: also the 1e6-per-rank 3D run at -np 2), LIMIT (seconds per call, 600)
set -u
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
OUTDIR=${1:-$ROOT/bench/results}
BIN=${BIN:-$ROOT/build/gridsph}
MPIEXEC=${MPIEXEC:-mpirun}
REPEAT=${REPEAT:-3}
MODES=${MODES:-double,grid}
BIG=${BIG:-1}
LIMIT=${LIMIT:-600}
# Open MPI as root (containers) and one OpenMP thread per rank.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
mkdir -p "$OUTDIR"
OUT=$OUTDIR/mpi_scaling.jsonl
: >"$OUT"

# one LABEL NP ARGS...: a bench call, its JSON line appended with the label and rank count.
one() {
  local label=$1 np=$2
  shift 2
  local cmd=("$BIN" bench "$@" --json -j 1)
  [ "$np" -gt 1 ] && cmd=("$MPIEXEC" --oversubscribe -np "$np" "${cmd[@]}")
  local line
  if line=$(timeout "$LIMIT" "${cmd[@]}" | grep '^{' | tail -1) && [ -n "$line" ]; then
    printf '{"label":"%s","np":%d,"result":%s}\n' "$label" "$np" "$line" >>"$OUT"
    echo "ok    $label np=$np"
  else
    echo "FAIL  $label np=$np (${cmd[*]})" >&2
  fi
}

for rep in $(seq "$REPEAT"); do
  for ref in dsph2d dsph3d; do
    steps=100 warm=20
    [ $ref = dsph3d ] && steps=10 warm=3
    for np in 1 2; do one "$ref" $np --reference $ref -p "$MODES" --steps $steps --warmup $warm; done
  done
done
# Communication volume at 4 ranks (one repeat: counts, not times).
one dsph2d 4 --reference dsph2d -p double --steps 20 --warmup 5
one dsph3d 4 --reference dsph3d -p double --steps 5 --warmup 2
if [ "$BIG" = 1 ]; then
  one big3d 2 "$ROOT/cases/dam_break_3d.toml" --particles 2e6 -p double --steps 3 --warmup 1
fi

/usr/bin/python3 - "$OUT" <<'EOF'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
groups = {}
for r in rows:
    res = r["result"]
    for m in res.get("modes", [res]):
        groups.setdefault((r["label"], r["np"], m["precision"]), []).append((res, m))
print("| case | ranks | mode | particles | runs | particle-steps/s (median) | exchange share (max rank) | "
      "halo/step (per rank) | bytes sent/step (per rank) | imbalance fluid |")
print("|---|---|---|---|---|---|---|---|---|---|")
for (label, np, mode), v in sorted(groups.items()):
    ps = statistics.median(m["particle_steps_per_s"] for _, m in v)
    ranks = v[-1][1].get("ranks", [])
    share = "-" if not ranks else "%.1f %%" % (100 * statistics.median(
        max(x["exchange_share"] for x in m["ranks"]) for _, m in v))
    halo = "-" if not ranks else " / ".join("%.0f" % x["halo_particles_per_step"] for x in ranks)
    byt = "-" if not ranks else " / ".join("%.0f" % x["bytes_sent_per_step"] for x in ranks)
    imb = "-" if not ranks else "%.3f" % v[-1][1]["imbalance"]["fluid"]
    print("| %s | %d | %s | %d | %d | %.4g | %s | %s | %s | %s |" % (label, np, mode, v[-1][0]["particles"], len(v),
                                                                   ps, share, halo, byt, imb))
EOF
