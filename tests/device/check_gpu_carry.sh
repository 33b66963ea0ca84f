#!/usr/bin/env bash
# scripts/gpu_carry.sh's bundle starts where neither the project's libraries nor its source tree
# are: it is built from a copy of the source tree, the copy and the bundle are then moved, and the
# moved bundle's programs run with an empty environment (LD_LIBRARY_PATH empty), resolve every
# library but glibc's inside the bundle, hold no AVX-512 instruction (x86-64-v3 host code), find
# the case files beside themselves, and the CUDA backend in them reports clearly that this machine
# has no device. Costly (the nvcc build of the whole backend for sm_90): registered only with
# -DGRIDSPH_CARRY_TEST=ON (tests/CMakeLists.txt). A second run rebuilds only what changed.
#
# usage: check_gpu_carry.sh SOURCE_DIR WORK_DIR
set -u
SRC=$1
WORK=$2
mkdir -p "$WORK"
fails=0 passes=0
check() {  # check "what" command...: one line per check
  local what=$1
  shift
  if "$@" >"$WORK/check.out" 2>&1; then
    echo "ok   $what"
    passes=$((passes + 1))
  else
    echo "FAIL $what"
    tail -20 "$WORK/check.out"
    fails=$((fails + 1))
  fi
}

# A copy of the source tree (tracked and untracked-not-ignored files, as the device transport
# carries them), modification times kept so that the build tree in WORK/build stays incremental.
rm -rf "$WORK/src" "$WORK/src.moved" "$WORK/bundle"
mkdir -p "$WORK/src"
git -C "$SRC" ls-files -co --exclude-standard -z | tar -C "$SRC" --null -T - -cf - | tar -C "$WORK/src" -xpf -

t0=$(date +%s)
if ! CARRY="$WORK/src/gpu-carry" CARRY_BUILD="$WORK/build" bash "$WORK/src/scripts/gpu_carry.sh" >"$WORK/carry.log" 2>&1; then
  tail -40 "$WORK/carry.log"
  echo "FAIL scripts/gpu_carry.sh"
  echo "0 passed, 1 failed"
  exit 1
fi
echo "ok   scripts/gpu_carry.sh built the bundle in $(($(date +%s) - t0)) s"
sed -n '1,7p' "$WORK/src/gpu-carry/MANIFEST.txt"
grep SUMMARY "$WORK/src/gpu-carry/MANIFEST.txt"

# The source tree moves away (the path compiled into the tests no longer exists), and so does
# the bundle.
mv "$WORK/src" "$WORK/src.moved"
mv "$WORK/src.moved/gpu-carry" "$WORK/bundle"
B=$WORK/bundle
bare() { env -i PATH=/usr/bin:/bin LD_LIBRARY_PATH= HOME="$WORK" "$@"; }

check "bundle under 64 MiB ($(du -sm "$B" | cut -f1) MiB)" test "$(du -sk "$B" | cut -f1)" -le $((64 * 1024))
for p in gridsph gridsph_tests; do
  check "$p: ldd finds every library" bash -c "! env -i LD_LIBRARY_PATH= ldd '$B/$p' | grep 'not found'"
  check "$p: every library outside glibc and the C++ runtime from the bundle's lib/" bash -c "
    env -i LD_LIBRARY_PATH= ldd '$B/$p' | awk '\$2 == \"=>\" {print \$1, \$3}' |
      grep -Ev '^(libc|libm|libpthread|libdl|librt|libutil|libstdc\\+\\+|libgcc_s)\\.so' | grep -v ' $B/lib/' | grep . && exit 1 || exit 0"
  check "$p: the device code (.nv_fatbin) survived the strip" bash -c "readelf -SW '$B/$p' | grep -q '\.nv_fatbin'"
  check "$p: no AVX-512 instruction (x86-64-v3 host code)" bash -c "! objdump -d --no-show-raw-insn '$B/$p' | grep -q '%zmm'"
done
check "gridsph --version starts with an empty environment" bare "$B/gridsph" --version
check "gridsph bench on the cpu runs" bare "$B/gridsph" bench --backend cpu --particles 2000 --steps 2 --warmup 0 --threads 1
check "gridsph bench --backend cuda says there is no device (exit != 0, named)" bash -c "
  out=\$(env -i PATH=/usr/bin:/bin LD_LIBRARY_PATH= '$B/gridsph' bench --backend cuda --particles 2000 --steps 1 2>&1)
  rc=\$?; echo \"\$out\"; [ \$rc -ne 0 ] && grep -qi 'cuda' <<<\"\$out\""
check "gridsph_tests reads the case files beside itself (source tree moved)" bare "$B/gridsph_tests" \
  --gtest_filter='CaseReader.DefaultCaseIsTheShippedFile:CaseBuilder.ShippedCasesParseAndBuild:CaseBuilder.NoFluidWithinHalfDxOfABoundaryInShippedCases'
check "gridsph_tests: the CUDA backend reports no device (NoDevice/*)" bare "$B/gridsph_tests" --gtest_filter='NoDevice/*'
check "bench/cuda_bench.sh's filter selects nothing without a device (the script fails, not passes)" bash -c "
  [ \$(env -i LD_LIBRARY_PATH= '$B/gridsph_tests' --gtest_list_tests --gtest_filter='*/Cuda_*' | grep -c '^  ') = 0 ]"
check "MANIFEST.txt lists the kernels" grep -q "SUMMARY [1-9][0-9]* kernels" "$B/MANIFEST.txt"

echo "$passes passed, $fails failed"
[ $fails = 0 ]
