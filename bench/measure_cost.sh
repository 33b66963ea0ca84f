#!/usr/bin/env bash
# The cost of measuring every step: the default dam break scaled to about N particles, run for a
# number of steps without measures and with 10 points, 2 elevation gauges, 1 flow gate and the
# force on the far wall every step ([[measure.*]]), on the CPU and on the CUDA backend (the emulated device in a build without
# a GPU, GRIDSPH_EMULATED_BIN). Prints the loop's seconds per step of both runs and the measures'
# share of the step (run.json's wall_time_s.measure over the loop). The order of the two runs
# alternates over REPEAT pairs and the medians are reported.
#
# usage: bench/measure_cost.sh            env: GRIDSPH_BIN (build/gridsph), GRIDSPH_EMULATED_BIN,
#        N (100000), STEPS (200), EMU_STEPS (10), THREADS (all cores), REPEAT (3), EMU_PROTECT (0)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="${GRIDSPH_BIN:-$here/build/gridsph}"
emu="${GRIDSPH_EMULATED_BIN:-$here/build/tests/gridsph_emulated}"
n="${N:-100000}"
steps="${STEPS:-200}"
emu_steps="${EMU_STEPS:-10}"
threads="${THREADS:-0}"
repeat="${REPEAT:-3}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# dx for about n particles: the default case has 2048 fluid particles at a/32 (and 1362 boundary
# ones); the fluid goes as 1/dx^2, the boundary as 1/dx, so the fluid is about 0.9 n at 10^5
dx=$(awk -v n="$n" 'BEGIN { printf "%.10g", 0.05715 / (32 * sqrt(0.9 * n / 2048)) }')
# the case without its own measure (the column gauge, the last table of the file)
sed '/^\[\[measure\./,$d' "$here/cases/dam_break_2d.toml" > "$tmp/plain.toml"
{ cat "$tmp/plain.toml"; cat <<'TOML'

[[measure.point]]
name = "points"
from = [0.02, 0.005]
to = [0.2286, 0.005]
n = 10
every_steps = 1

[[measure.elevation]]
name = "levels"
at = [[0.03], [0.15]]
every_steps = 1

[[measure.flow]]
name = "gate"
centre = [0.1, 0.05]
normal = [1.0, 0.0]
size = [0.1]
every_steps = 1

[[measure.force]]
name = "far_wall"
min = [0.2286, -0.02]
max = [0.25, 0.3]
every_steps = 1
TOML
} > "$tmp/measured.toml"

field() {  # field RUN_DIR KEY -> wall_time_s.KEY of run.json
  /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1] + '/run.json'))['wall_time_s'][sys.argv[2]])" "$1" "$2"
}
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

bench_one() {  # bench_one LABEL BINARY STEPS ARGS...
  local label="$1" binary="$2" k="$3"
  shift 3
  : > "$tmp/plain.s"; : > "$tmp/measured.s"; : > "$tmp/share"
  for r in $(seq "$repeat"); do
    local order="plain measured"
    [ $((r % 2)) -eq 0 ] && order="measured plain"
    for which in $order; do
      GRIDSPH_EMU_PROTECT=0 "$binary" run "$tmp/$which.toml" --out "$tmp/out_$which" --overwrite --quiet \
        --set "resolution.dx=$dx" --set time.frame_every=0 --max-steps "$k" --threads "$threads" "$@" >/dev/null 2>&1 ||
        [ $? -eq 130 ]
      awk -v l="$(field "$tmp/out_$which" loop)" -v k="$k" 'BEGIN { print l / k }' >> "$tmp/$which.s"
      if [ "$which" = measured ]; then
        awk -v m="$(field "$tmp/out_$which" measure)" -v l="$(field "$tmp/out_$which" loop)" \
          'BEGIN { print 100 * m / l }' >> "$tmp/share"
      fi
    done
  done
  local p m s
  p=$(median < "$tmp/plain.s"); m=$(median < "$tmp/measured.s"); s=$(median < "$tmp/share")
  awk -v l="$label" -v p="$p" -v m="$m" -v s="$s" 'BEGIN {
    printf "%-28s %12.4g %12.4g %+9.2f %% %9.2f %%\n", l, p, m, 100 * (m / p - 1), s }'
}

particles=$("$bin" check "$tmp/plain.toml" --set "resolution.dx=$dx" 2>&1 | awk '/particles/ { print; exit }')
echo "dam break at dx = $dx m: $particles"
printf "%-28s %12s %12s %11s %11s\n" "backend" "s/step" "s/step meas" "difference" "measure"
bench_one "cpu ($(nproc) cores)" "$bin" "$steps"
if [ -x "$emu" ]; then
  # Without the emulator's host-access protection (GRIDSPH_EMU_PROTECT=0): with it, every copy,
  # fill and launch opens and closes the pages of every device allocation (mprotect, several
  # microseconds apiece), a checking cost that scales with the number of operations, not with the
  # work a device would do. EMU_PROTECT=1 measures with it.
  export GRIDSPH_EMU_PROTECT="${EMU_PROTECT:-0}"
  bench_one "cuda (emulated device)" "$emu" "$emu_steps" --backend cuda
else
  echo "cuda: no emulated device program ($emu)"
fi
