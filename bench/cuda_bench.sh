#!/usr/bin/env bash
# The one script for a GPU machine: 15 minutes of device time in all, at most 10 per command, and
# only what is written under $OUT comes back (8 files at most). It builds nothing: it runs the
# bundle that scripts/gpu_carry.sh made here and that travels with the working tree
# (carry: gpu-carry). It fits in BUDGET seconds (540), each part under a limit of its own, and it
# writes as it goes, so that a run cut short still reports what it did:
#   1 info      nvidia-smi, ldd of both programs (a library "not found" is a failure), the
#               kernels' registers / stack / local memory (cuobjdump, where present)
#   2 smoke     a short bench of every mode in 2D and 3D
#   3 memcheck  compute-sanitizer --tool memcheck on a tiny case in two modes
#   4 tests     the CUDA tests (a filter that must select more than 0), one process per test
#               suite (a kernel fault poisons the CUDA context for every later test of its
#               process), each under GROUP_MAX; a failing or unfinished test (its process died
#               or ran out of time) is re-run alone with CUDA_LAUNCH_BLOCKING=1
#   5 bench     2D at 1e5, 1e6, 4e6 and 3D at 1e6 particles in every mode, and the CPU at 1e6
#               for the ratio; a row that its part's remaining time cannot hold is skipped, and
#               the summary says so
# Files under $OUT: cuda_bench.log (every command and its output), summary.txt (a line per part
# and per bench row, the first thing to read), tests.xml (the test suites' JUnit XML, merged),
# bench.csv (a row per bench call).
# It needs bash, coreutils (timeout), grep, sed, awk: the device machine may have no python3.
#
# usage: bench/cuda_bench.sh
# env:   OUT            results folder (default out/cuda_bench in the repository)
#        GRIDSPH_BIN    the program (default gpu-carry/gridsph)
#        GRIDSPH_TESTS  the test program (default gpu-carry/gridsph_tests)
#        BUDGET         seconds for everything (540); the parts' limits are scaled to it
#        MATRIX         full (the GPU) | small (the rehearsal on the emulated device, CI)
#        TEST_FILTER    gtest filter of part 4 (default '*/Cuda_*': every test parameterised by
#                       a CUDA combo, tests/support/backends.hpp; a device-less program has none)
#        REHEARSAL=1    no GPU here: nvidia-smi and compute-sanitizer may be absent (said, not
#                       failed)
#        GROUP_MAX, RERUN_MAX  seconds for one test process (90 at the full budget), one re-run
#        MIN_ROW, ROW_MAX      a bench row needs MIN_ROW seconds left (8) and gets ROW_MAX (60)
# On the GPU machine: run `bash bench/cuda_bench.sh` from the repository root, carrying gpu-carry,
# with a timeout of 600 s (the device sets OUT).
set -u
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
OUT=${OUT:-$ROOT/out/cuda_bench}
BIN=${GRIDSPH_BIN:-$ROOT/gpu-carry/gridsph}
TESTS=${GRIDSPH_TESTS:-$ROOT/gpu-carry/gridsph_tests}
BUDGET=${BUDGET:-540}
MATRIX=${MATRIX:-full}
FILTER=${TEST_FILTER:-*/Cuda_*}
REHEARSAL=${REHEARSAL:-0}
CASE3D=$ROOT/cases/dam_break_3d.toml
MODES="double single grid gridf"
export PATH=$PATH:/usr/local/cuda/bin:/usr/local/cuda/compute-sanitizer  # the tools, wherever the toolkit put them

mkdir -p "$OUT"
LOG=$OUT/cuda_bench.log
SUMMARY=$OUT/summary.txt
CSV=$OUT/bench.csv
XML=$OUT/tests.xml
: >"$LOG"
: >"$SUMMARY"
echo "part,backend,mode,dim,requested,particles,steps,seconds,particle_steps_per_s,rc" >"$CSV"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

T0=$(date +%s)
DEADLINE=$((T0 + BUDGET))
now() { date +%s; }
log() { echo "$*" >>"$LOG"; }
say() { echo "$*" | tee -a "$SUMMARY" >>"$LOG"; echo "$*"; }  # summary, log and stdout

# Each part's share of the budget (at 540 s: 30, 60, 100, 170, 170 = 530, 10 s to spare).
part_limit() { echo $(($1 * BUDGET / 540)); }
PART_END=0
PART_START=0
begin_part() {  # NUMBER NAME LIMIT
  PART_NO=$1 PART_NAME=$2 PART_LIMIT=$3
  PART_START=$(now)
  PART_END=$((PART_START + PART_LIMIT))
  [ $PART_END -gt $DEADLINE ] && PART_END=$DEADLINE
  PART_STATUS=ok PART_NOTE=""
  log ""
  log "## part $PART_NO: $PART_NAME (limit $PART_LIMIT s, $(date -u +%H:%M:%S))"
}
fail_part() { PART_STATUS=FAIL; PART_NOTE="$PART_NOTE $*"; }
note_part() { PART_NOTE="$PART_NOTE $*"; }
end_part() {
  local took=$(($(now) - PART_START))
  say "PART $PART_NO $PART_NAME: $PART_STATUS in $took s (limit $PART_LIMIT s)${PART_NOTE:+ -}$PART_NOTE"
}
left() { echo $((PART_END - $(now))); }  # seconds left in this part

# run LIMIT CMD...: the command, its output into the log; its exit status (124: timed out).
run() {
  local lim=$1
  shift
  log "\$ $*"
  timeout -k 5 "$lim" "$@" </dev/null >>"$LOG" 2>&1
  local rc=$?
  log "(exit $rc)"
  return $rc
}

# bench PART BACKEND MODE N DIM [--steps K --warmup W]: one `gridsph bench` call, a CSV row and a
# summary line. Skipped when this part has less than MIN_ROW seconds left; at most ROW_MAX
# seconds, so that one slow row cannot take the rows after it.
MIN_ROW=${MIN_ROW:-8}
ROW_MAX=${ROW_MAX:-60}
ROWS_RUN=0 ROWS_SKIPPED=0 ROWS_FAILED=0
bench() {
  local part=$1 backend=$2 mode=$3 n=$4 dim=$5
  shift 5
  local lim
  lim=$(left)
  if [ "$lim" -lt "$MIN_ROW" ]; then
    ROWS_SKIPPED=$((ROWS_SKIPPED + 1))
    say "  $part $backend $mode ${dim}D n=$n: SKIPPED (the part's time is spent)"
    echo "$part,$backend,$mode,$dim,$n,,,,,skipped" >>"$CSV"
    return
  fi
  [ "$lim" -gt "$ROW_MAX" ] && lim=$ROW_MAX
  local cmd=("$BIN" bench)
  [ "$dim" = 3 ] && cmd+=("$CASE3D")
  cmd+=(--backend "$backend" --precision "$mode" --particles "$n" --json "$@")
  log "\$ ${cmd[*]}"
  local t=$(now)
  timeout -k 5 "$lim" "${cmd[@]}" </dev/null >"$TMP/bench.out" 2>>"$LOG"
  local rc=$?
  cat "$TMP/bench.out" >>"$LOG"
  log "(exit $rc, $(($(now) - t)) s)"
  ROWS_RUN=$((ROWS_RUN + 1))
  # --json: one JSON object (nlohmann's compact dump) on the last line of stdout.
  local j f=()
  j=$(tail -n 1 "$TMP/bench.out")
  for key in particles steps seconds particle_steps_per_s; do
    f+=("$(sed -n "s/.*\"$key\":\([-0-9.eE+]*\).*/\1/p" <<<"$j")")
  done
  echo "$part,$backend,$mode,$dim,$n,${f[0]},${f[1]},${f[2]},${f[3]},$rc" >>"$CSV"
  if [ $rc -ne 0 ] || [ -z "${f[3]}" ]; then
    ROWS_FAILED=$((ROWS_FAILED + 1))
    fail_part "$backend/$mode/${dim}D/$n exit $rc"
    say "  $part $backend $mode ${dim}D n=$n: FAILED (exit $rc$([ $rc = 124 ] && echo ', timed out'))"
  else
    say "  $part $backend $mode ${dim}D n=$n: ${f[0]} particles, ${f[1]} steps, ${f[2]} s, ${f[3]} particle-steps/s"
  fi
}

say "gridsph CUDA bench $(date -u +%Y-%m-%dT%H:%M:%SZ) on $(hostname): matrix $MATRIX, budget $BUDGET s, program $BIN"
[ "$REHEARSAL" = 1 ] && say "REHEARSAL: no GPU; the CUDA backend is the emulated device"

# ---- 1 info ---------------------------------------------------------------------------------
begin_part 1 info "$(part_limit 30)"
if command -v nvidia-smi >/dev/null; then
  run 15 nvidia-smi || fail_part "nvidia-smi exit $?"
  run 15 nvidia-smi --query-gpu=name,driver_version,memory.total,clocks.max.sm --format=csv
elif [ "$REHEARSAL" = 1 ]; then
  note_part "nvidia-smi absent (rehearsal)"
else
  fail_part "nvidia-smi absent"
fi
run 5 nproc
# What the bundle is (commit, flags, floors, ptxas's kernel report), when it is the carried one.
manifest=$(dirname "$BIN")/MANIFEST.txt
if [ -f "$manifest" ]; then
  log "\$ cat $manifest"
  cat "$manifest" >>"$LOG"
  note_part "bundle $(sed -n 's/^commit: *//p' "$manifest" | cut -c1-12)"
fi
for b in "$BIN" "$TESTS"; do
  if [ ! -x "$b" ]; then
    fail_part "$b missing"
    continue
  fi
  run 10 ldd "$b"
  if ldd "$b" | grep -q "not found"; then fail_part "ldd $(basename "$b"): $(ldd "$b" | grep -c 'not found') not found"; fi
done
if command -v cuobjdump >/dev/null && [ "$REHEARSAL" != 1 ]; then
  timeout 20 cuobjdump --dump-resource-usage "$BIN" >"$TMP/res.txt" 2>&1
  cat "$TMP/res.txt" >>"$LOG"
  note_part "$(awk '/Function /{n++} /REG:/{split($1,a,":"); if (a[2]+0 > m) m = a[2]+0;
    for (i = 1; i <= NF; i++) if ($i ~ /^LOCAL:/) { split($i, l, ":"); if (l[2] + 0 > 0) loc++ } }
    END {printf "kernels %d, max REG %d, %d with local memory (spills)", n, m, loc}' "$TMP/res.txt")"
else
  note_part "cuobjdump absent or rehearsal: kernel resources from scripts/gpu_carry.sh's MANIFEST.txt"
fi
end_part

# ---- 2 smoke --------------------------------------------------------------------------------
# 3D at 2e4: the 3D dam break scaled below ~1.5e4 particles has walls thicker than its domain's
# margin (the case reader refuses it).
if [ "$MATRIX" = full ]; then SMOKE_N=1e4; else SMOKE_N=1500; fi
begin_part 2 smoke "$(part_limit 60)"
for mode in $MODES; do bench smoke cuda "$mode" "$SMOKE_N" 2 --steps 5 --warmup 1; done
for mode in $MODES; do bench smoke cuda "$mode" 2e4 3 --steps 5 --warmup 1; done
end_part

# ---- 3 memcheck -----------------------------------------------------------------------------
begin_part 3 memcheck "$(part_limit 100)"
if command -v compute-sanitizer >/dev/null; then
  first=1
  for spec in "double 2" "grid 3"; do
    set -- $spec
    lim=$(left)
    # The first of the two checks gets half the part's time, so that the second one runs too.
    [ $first = 1 ] && lim=$((lim / 2))
    first=0
    [ "$lim" -lt 10 ] && { note_part "$1 ${2}D skipped (time)"; continue; }
    cmd=(compute-sanitizer --tool memcheck --error-exitcode 99 --print-limit 20 "$BIN" bench)
    [ "$2" = 3 ] && cmd+=("$CASE3D")
    cmd+=(--backend cuda --precision "$1" --particles $([ "$2" = 3 ] && echo 2e4 || echo 1500) --steps 3 --warmup 1)
    if run "$lim" "${cmd[@]}"; then
      note_part "$1 ${2}D clean"
    else
      fail_part "$1 ${2}D exit $?"
    fi
  done
elif [ "$REHEARSAL" = 1 ]; then
  note_part "compute-sanitizer absent (rehearsal): skipped"
else
  fail_part "compute-sanitizer absent"
fi
end_part

# ---- 4 tests --------------------------------------------------------------------------------
begin_part 4 tests "$(part_limit 170)"
timeout 60 "$TESTS" --gtest_list_tests --gtest_filter="$FILTER" >"$TMP/list.txt" 2>>"$LOG"
# gtest's list: "Suite." lines, then "  test  # GetParam() = ..." lines.
awk '/^[^ ]/ {suite = $1} /^  [^ ]/ {print suite $1}' "$TMP/list.txt" >"$TMP/names.txt"
selected=$(wc -l <"$TMP/names.txt")
say "TESTS selected $selected by filter '$FILTER' in $(basename "$TESTS")"
# A group gets at most GROUP_MAX seconds, so that one that hangs leaves time for the others.
GROUP_MAX=${GROUP_MAX:-$(part_limit 90)}
RERUN_MAX=${RERUN_MAX:-$GROUP_MAX}  # and a re-run alone, RERUN_MAX
passed=0 failed=0 unfinished=0 alone=0
: >"$TMP/failed.txt"
: >"$TMP/lost.txt"
if [ "$selected" -eq 0 ]; then
  fail_part "the filter selects no test (no CUDA device found by the test program?)"
else
  g=0
  for suite in $(sed 's/\.[^.]*$//' "$TMP/names.txt" | awk '!seen[$0]++'); do
    g=$((g + 1))
    awk -v s="$suite." 'index($0, s) == 1' "$TMP/names.txt" >"$TMP/group.txt"
    lim=$(left)
    if [ "$lim" -lt 5 ]; then
      n=$(wc -l <"$TMP/group.txt")
      unfinished=$((unfinished + n))
      say "  group $suite: SKIPPED ($n tests, the part's time is spent)"
      continue
    fi
    [ "$lim" -gt "$GROUP_MAX" ] && lim=$GROUP_MAX
    log "\$ $TESTS --gtest_filter=<the $suite tests> --gtest_output=xml:group$g.xml  (limit $lim s)"
    timeout -k 5 "$lim" "$TESTS" --gtest_filter="$(paste -sd: "$TMP/group.txt")" --gtest_output="xml:$TMP/group$g.xml" \
      </dev/null >"$TMP/group.out" 2>&1
    rc=$?
    cat "$TMP/group.out" >>"$LOG"
    log "(exit $rc)"
    ok=$(grep -c '^\[       OK \]' "$TMP/group.out")
    grep -E '^\[  FAILED  \] [^ ,]+ \(' "$TMP/group.out" | awk '{print $3}' >"$TMP/group_failed.txt"
    nbad=$(grep -c . "$TMP/group_failed.txt")
    # A test that neither passed nor failed: the process died (a fault) or ran out of time in it.
    while read -r t; do
      grep -qF -e "[       OK ] $t (" -e "[  FAILED  ] $t (" "$TMP/group.out" || echo "$t"
    done <"$TMP/group.txt" >"$TMP/group_lost.txt"
    nlost=$(grep -c . "$TMP/group_lost.txt")
    passed=$((passed + ok))
    failed=$((failed + nbad))
    cat "$TMP/group_failed.txt" >>"$TMP/failed.txt"
    cat "$TMP/group_lost.txt" >>"$TMP/lost.txt"
    say "  group $suite: $ok passed, $nbad failed, $nlost unfinished (exit $rc$([ $rc = 124 ] && echo ', out of time'))"
  done
  # Each failed and each unfinished test alone, with synchronous launches: the first faulting
  # kernel is then the one the error names. A failure stays a failure (the re-run is for the
  # diagnosis: a pass alone says an earlier test poisoned the context); an unfinished test that
  # passes alone counts as passed, and its XML joins the others.
  j=0
  for list in failed lost; do
    while read -r t; do
      [ -z "$t" ] && continue
      j=$((j + 1))
      lim=$(left)
      if [ "$lim" -lt 5 ]; then
        say "  rerun $t: SKIPPED (time)"
        [ $list = lost ] && unfinished=$((unfinished + 1))
        continue
      fi
      [ "$lim" -gt "$RERUN_MAX" ] && lim=$RERUN_MAX
      xml=()
      [ $list = lost ] && xml=(--gtest_output="xml:$TMP/rerun$j.xml")
      if run "$lim" env CUDA_LAUNCH_BLOCKING=1 "$TESTS" --gtest_filter="$t" "${xml[@]}"; then
        say "  rerun $t alone ($list), CUDA_LAUNCH_BLOCKING=1: passed"
        [ $list = lost ] && passed=$((passed + 1)) alone=$((alone + 1))
      else
        rc=$?
        say "  rerun $t alone ($list), CUDA_LAUNCH_BLOCKING=1: FAILED (exit $rc)"
        [ $list = lost ] && failed=$((failed + 1))
      fi
    done <"$TMP/$list.txt"
  done
  # One JUnit file: every group's suites (and the unfinished tests' re-runs) in one <testsuites>.
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo '<testsuites name="gridsph CUDA tests">'
    for f in "$TMP"/group*.xml "$TMP"/rerun*.xml; do
      [ -f "$f" ] && sed -e '/^<?xml/d' -e '/^<testsuites/d' -e '/^<\/testsuites>/d' "$f"
    done
    echo '</testsuites>'
  } >"$XML"
  [ $failed -gt 0 ] && fail_part "$failed failed"
  [ $unfinished -gt 0 ] && fail_part "$unfinished unfinished"
fi
say "TESTS passed $passed failed $failed unfinished $unfinished of $selected ($alone of the passed alone, after their group ran out)"
end_part

# ---- 5 bench --------------------------------------------------------------------------------
begin_part 5 bench "$(part_limit 170)"
if [ "$MATRIX" = full ]; then
  # Default (size-aware) steps: 100 up to 3e5 particles, 30 at 1e6, 10 at 4e6. The rows most
  # worth having first: 1e6 in 2D with the CPU beside it for the ratio, 3D, then 1e5 and 4e6.
  for mode in $MODES; do bench bench cuda "$mode" 1e6 2; done
  for mode in $MODES; do bench bench cpu "$mode" 1e6 2; done
  for mode in $MODES; do bench bench cuda "$mode" 1e6 3; done
  for mode in $MODES; do bench bench cuda "$mode" 1e5 2; done
  for mode in $MODES; do bench bench cuda "$mode" 4e6 2; done
else
  for mode in $MODES; do bench bench cuda "$mode" 3000 2 --steps 5 --warmup 1; done
  for mode in $MODES; do bench bench cpu "$mode" 3000 2 --steps 5 --warmup 1; done
  for mode in $MODES; do bench bench cuda "$mode" 2e4 3 --steps 3 --warmup 1; done
fi
note_part "$ROWS_RUN rows run, $ROWS_FAILED failed, $ROWS_SKIPPED skipped"
# cuda / cpu at the same mode, size and dimension, from the CSV.
awk -F, 'NR > 1 && $10 == "0" && $1 == "bench" {k = $3 " " $4 "D n=" $5; v[$2, k] = $9; keys[k] = 1}
  END {for (k in keys) if (v["cpu", k] > 0 && v["cuda", k] > 0) printf "RATIO cuda/cpu %s: %.3g\n", k, v["cuda", k] / v["cpu", k]}' \
  "$CSV" | sort | while read -r line; do say "$line"; done
end_part

say "DONE in $(($(now) - T0)) s of the $BUDGET s budget; results in $OUT"
grep -q ': FAIL' "$SUMMARY" && exit 1
exit 0
