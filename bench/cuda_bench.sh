#!/usr/bin/env bash
# CUDA backend benchmark for a GPU machine:
#   1. configure and build gridsph in Release with the CUDA backend,
#   2. run the CUDA tests (tests/backend/cuda_backend_test.cpp),
#   3. run `gridsph bench` on cuda for every precision mode at 1e4 .. 4e6 particles in 2D and at
#      1e5, 1e6 on the 3D dam break, and a few of the same on cpu for the GPU / CPU ratio.
# Everything (commands, output, one RESULT line per bench call, a summary table) goes to the log.
#
# usage: bench/cuda_bench.sh [LOG]        LOG defaults to bench_cuda.log
# env:   BUILD (build folder, default build-cuda-release), STEPS_GPU (200), STEPS_CPU (20),
#        LIMIT (seconds per bench call, 120), SKIP_BUILD=1, SKIP_TESTS=1
set -u
LOG=${1:-bench_cuda.log}
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${BUILD:-$ROOT/build-cuda-release}
STEPS_GPU=${STEPS_GPU:-200}
STEPS_CPU=${STEPS_CPU:-20}
LIMIT=${LIMIT:-120}
BIN=$BUILD/gridsph
CASE3D=$ROOT/cases/dam_break_3d.toml
MODES="double single grid gridf"

: >"$LOG"
log() { echo "$*" | tee -a "$LOG"; }
run_logged() {  # run a command, its output into the log; returns its exit status
  log "\$ $*"
  "$@" >>"$LOG" 2>&1
  local rc=$?
  log "(exit $rc)"
  return $rc
}

log "# gridsph CUDA benchmark, $(date -u +%Y-%m-%dT%H:%M:%SZ), $(hostname)"
run_logged nvidia-smi --query-gpu=name,driver_version,memory.total,clocks.max.sm --format=csv
run_logged nproc

if [ "${SKIP_BUILD:-0}" != 1 ]; then
  GEN=()
  command -v ninja >/dev/null 2>&1 && GEN=(-G Ninja)
  run_logged cmake -S "$ROOT" -B "$BUILD" "${GEN[@]}" -DCMAKE_BUILD_TYPE=Release -DGRIDSPH_CUDA=ON \
    -DGRIDSPH_BENCH=OFF || { log "configure failed"; exit 1; }
  run_logged timeout 1800 cmake --build "$BUILD" --parallel "$(nproc)" || { log "build failed"; exit 1; }
fi

if [ "${SKIP_TESTS:-0}" != 1 ]; then
  run_logged timeout 600 "$BUILD/tests/gridsph_tests" --gtest_filter='Cuda*'
  # the test run prints its own verdict; a failure does not stop the benchmark
fi

# bench BACKEND MODE N STEPS DIM [CASE]
bench() {
  local backend=$1 mode=$2 n=$3 steps=$4 dim=$5 case=${6:-}
  local out
  out=$(mktemp)
  local cmd=(timeout "$LIMIT" "$BIN" bench)
  [ -n "$case" ] && cmd+=("$case")
  cmd+=(--backend "$backend" --precision "$mode" --particles "$n" --steps "$steps" --json)
  log "\$ ${cmd[*]}"
  "${cmd[@]}" >"$out" 2>>"$LOG"
  local rc=$?
  cat "$out" >>"$LOG"
  log "(exit $rc)"
  if [ $rc -eq 0 ]; then
    # One line per call: the bench JSON plus what was asked, for the summary below.
    python3 - "$out" "$backend" "$mode" "$n" "$dim" "${case:-builtin 2D}" >>"$LOG" <<'EOF' || log "RESULT-PARSE-FAILED"
import json, sys
path, backend, mode, n, dim, case = sys.argv[1:]
lines = [l for l in open(path).read().splitlines() if l.strip()]
j = json.loads(lines[-1])  # --json: one JSON object on the last line of stdout
j.update({"_backend": backend, "_mode": mode, "_n": float(n), "_dim": int(dim), "_case": case})
print("RESULT " + json.dumps(j, sort_keys=True))
EOF
  fi
  rm -f "$out"
}

log "## cuda, 2D"
for mode in $MODES; do
  for n in 1e4 1e5 1e6 4e6; do bench cuda "$mode" "$n" "$STEPS_GPU" 2; done
done
log "## cuda, 3D dam break"
for mode in $MODES; do
  for n in 1e5 1e6; do bench cuda "$mode" "$n" "$STEPS_GPU" 3 "$CASE3D"; done
done
log "## cpu, for the ratio"
for mode in $MODES; do
  for n in 1e5 1e6; do bench cpu "$mode" "$n" "$STEPS_CPU" 2; done
  bench cpu "$mode" 1e5 "$STEPS_CPU" 3 "$CASE3D"
done

log "## summary (particle steps per second; ratio = cuda / cpu at the same mode, size and case)"
python3 - "$LOG" <<'EOF' | tee -a "$LOG"
import json, sys
rows = [json.loads(l[7:]) for l in open(sys.argv[1]) if l.startswith("RESULT ")]
key = lambda r: (r["_mode"], r["_dim"], r["_n"])
cpu = {key(r): r for r in rows if r["_backend"] == "cpu"}
print(f"{'backend':7} {'mode':6} {'dim':>3} {'requested':>10} {'particles':>10} {'steps':>6} {'seconds':>9} {'p-steps/s':>11} {'cuda/cpu':>8}")
for r in rows:
    c = cpu.get(key(r)) if r["_backend"] == "cuda" else None
    ratio = f"{r['particle_steps_per_s'] / c['particle_steps_per_s']:8.1f}" if c and c.get("particle_steps_per_s") else ""
    print(f"{r['_backend']:7} {r['_mode']:6} {r['_dim']:>3} {r['_n']:>10.0e} {r.get('particles', ''):>10} "
          f"{r.get('steps', ''):>6} {r.get('seconds', 0):>9.3f} {r.get('particle_steps_per_s', 0):>11.4g} {ratio}")
EOF
log "# done; log in $LOG"
