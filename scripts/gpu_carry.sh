#!/usr/bin/env bash
# Builds here, for the GPU machine, a bundle that starts there without building anything: the
# device machine has nvcc, CMake and the CUDA tools but none of the project's Debian libraries and
# no package registry, and all that reaches it is the working tree plus a few git-ignored folders
# of 64 MiB in all. So the bundle is one git-ignored folder, gpu-carry/:
#   gridsph, gridsph_tests   the CUDA backend only (no emulation, no view, no MPI), host code for
#                            x86-64-v3 (GRIDSPH_PORTABLE: not the AVX-512 of this machine), device
#                            code sm_90 (H100/H200) machine code, cudart linked statically
#   lib/                     every shared library ldd shows outside glibc and the C++ runtime
#                            (libfmt, libtomlplusplus, libgomp), found through an RPATH of
#                            $ORIGIN/lib (DT_RPATH, not RUNPATH: it also serves the carried
#                            libraries' own dependencies)
#   cases/, validation/      what the tests read (tests/support/source_files.hpp finds them beside
#                            the program when the source tree is not where it was built)
#   MANIFEST.txt             what it is: commit, flags, sizes, the glibc it needs, the kernels'
#                            registers / spills / stack (ptxas -v of this build; cuobjdump where
#                            this machine has one)
# libstdc++ and libgcc_s are not carried, on purpose: Debian 12's libstdc++ needs glibc 2.36
# (arc4random), so carrying it would raise the bundle's glibc floor from 2.35 (the programs' own
# newest symbol, hypot in gridsph_tests; gridsph needs 2.34) to 2.36 and refuse Ubuntu 22.04,
# whose own C++ runtime (GCC 12) already has every GLIBCXX version the programs use (3.4.29, GCC
# 11). glibc cannot be carried at all. MANIFEST.txt names both floors; the device script's ldd
# check says at once if the device is below them.
#
# usage: scripts/gpu_carry.sh            env: CARRY (the bundle, default gpu-carry),
#                                             CARRY_BUILD (the build tree, default build-carry),
#                                             JOBS (default 2), NICE (default 10)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
CARRY=${CARRY:-$ROOT/gpu-carry}
BUILD=${CARRY_BUILD:-$ROOT/build-carry}
JOBS=${JOBS:-2}
NICE=${NICE:-10}
LIMIT_MB=64
export PATH=/usr/local/cuda/bin:$PATH
command -v nvcc >/dev/null || { echo "gpu_carry: nvcc not found (/usr/local/cuda/bin)" >&2; exit 2; }

# ccache where installed, as scripts/build.sh: CCACHE_BASEDIR makes a copy of the tree in another
# folder (tests/device/check_gpu_carry.sh builds from one) hit the same entries.
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_CUDA_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$ROOT"
fi

t0=$(date +%s)
mkdir -p "$BUILD"
# -Xptxas=-v: ptxas reports each kernel's registers, spills and stack in the build log (the only
# report this machine can make: it has no cuobjdump).
nice -n "$NICE" cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DGRIDSPH_CUDA=ON -DGRIDSPH_PORTABLE=ON -DCMAKE_CUDA_ARCHITECTURES=90-real \
  -DGRIDSPH_CUDA_EMULATION=OFF -DGRIDSPH_VIEW=OFF -DGRIDSPH_MPI=OFF -DGRIDSPH_HDF5=OFF -DGRIDSPH_PYTHON=OFF -DGRIDSPH_BENCH=OFF -DGRIDSPH_TESTS=ON \
  -DCMAKE_CUDA_FLAGS=-Xptxas=-v \
  "-DCMAKE_BUILD_RPATH=\$ORIGIN/lib" -DCMAKE_EXE_LINKER_FLAGS=-Wl,--disable-new-dtags "${launcher[@]}" \
  >"$BUILD/carry_configure.log" 2>&1 || { cat "$BUILD/carry_configure.log" >&2; exit 1; }
nice -n "$NICE" ninja -C "$BUILD" -j "$JOBS" gridsph gridsph_tests >"$BUILD/carry_build.log" 2>&1 ||
  { tail -50 "$BUILD/carry_build.log" >&2; exit 1; }
t_build=$(($(date +%s) - t0))
# ptxas reports only what this build compiled: its lines are appended to those of the earlier
# builds of this tree, and the report takes each kernel's latest.
grep -E '^ptxas info|bytes stack frame' "$BUILD/carry_build.log" >>"$BUILD/ptxas_report.log" || true

rm -rf "$CARRY"
mkdir -p "$CARRY/lib"
cp "$BUILD/gridsph" "$BUILD/tests/gridsph_tests" "$CARRY/"
strip --strip-unneeded "$CARRY/gridsph" "$CARRY/gridsph_tests"  # host symbols only; the fatbin stays
cp -r "$ROOT/cases" "$ROOT/validation" "$CARRY/"

# The libraries: everything ldd resolves but the dynamic loader, glibc and the C++ runtime (above),
# copied under their soname.
base_re='^(linux-vdso\.so|ld-linux-x86-64\.so|libc\.so|libm\.so|libpthread\.so|libdl\.so|librt\.so|libutil\.so|libstdc\+\+\.so|libgcc_s\.so)'
for bin in "$CARRY/gridsph" "$CARRY/gridsph_tests"; do
  ldd "$bin" | awk '$2 == "=>" && $3 ~ /^\// {print $1, $3}'
done | sort -u | while read -r soname path; do
  [[ $soname =~ $base_re ]] && continue
  cp -L "$path" "$CARRY/lib/$soname"
done

# Proof that it stands alone: with no LD_LIBRARY_PATH, every carried library resolves inside the
# bundle, and nothing is "not found".
fail=0
for bin in "$CARRY/gridsph" "$CARRY/gridsph_tests"; do
  deps=$(env -u LD_LIBRARY_PATH ldd "$bin")
  if grep -q "not found" <<<"$deps"; then echo "gpu_carry: $bin: a library is not found" >&2; fail=1; fi
  while read -r soname _ path _; do
    [[ $soname =~ $base_re ]] && continue
    case $path in "$CARRY"/lib/*) ;; *) echo "gpu_carry: $bin: $soname resolves to $path, not the bundle" >&2; fail=1 ;; esac
  done < <(awk '$2 == "=>"' <<<"$deps")
done
[ $fail = 0 ] || exit 1

size_kb=$(du -sk "$CARRY" | cut -f1)
newest() { objdump -T "$CARRY/gridsph" "$CARRY/gridsph_tests" "$CARRY"/lib/* 2>/dev/null | grep -o "$1[0-9.]*" |
  sort -t. -k2,2n -k3,3n -k4,4n -u | tail -1; }
glibc=$(newest GLIBC_2)
glibcxx=$(newest GLIBCXX_3)
{
  echo "gridsph GPU carry bundle"
  echo "commit:   $(git -C "$ROOT" rev-parse HEAD 2>/dev/null)$(git -C "$ROOT" diff --quiet 2>/dev/null || echo ' (with local changes)')"
  echo "built:    $(date -u +%Y-%m-%dT%H:%M:%SZ) on $(hostname), $(nvcc --version | tail -1)"
  echo "host:     -march=x86-64-v3 (C++ and nvcc -Xcompiler); device: sm_90 (CMAKE_CUDA_ARCHITECTURES=90-real)"
  echo "build:    ${t_build} s (configure + gridsph + gridsph_tests, $JOBS jobs)"
  echo "size:     $((size_kb / 1024)) MiB ($size_kb KiB), limit $LIMIT_MB MiB"
  echo "needs:    on the device, glibc with $glibc and libstdc++ with $glibcxx (the newest symbol versions used)"
  echo "carried:  $(cd "$CARRY/lib" && ls | tr '\n' ' ')"
  echo
  echo "kernels (ptxas -v of this build, sm_90):"
  /usr/bin/python3 "$ROOT/scripts/kernel_resources.py" ptxas "$BUILD/ptxas_report.log"
  if command -v cuobjdump >/dev/null; then
    echo
    echo "kernels (cuobjdump --dump-resource-usage gridsph):"
    cuobjdump --dump-resource-usage "$CARRY/gridsph" | /usr/bin/python3 "$ROOT/scripts/kernel_resources.py" cuobjdump -
  fi
} >"$CARRY/MANIFEST.txt"
cat "$CARRY/MANIFEST.txt"
if [ "$size_kb" -gt $((LIMIT_MB * 1024)) ]; then
  echo "gpu_carry: the bundle is $((size_kb / 1024)) MiB, over the $LIMIT_MB MiB that can travel" >&2
  exit 1
fi
echo "gpu_carry: $CARRY ready (carry it as 'gpu-carry'); bench/cuda_bench.sh uses it on the device"
