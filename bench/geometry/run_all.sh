#!/bin/sh
# The matrix of bench/geometry/README.md: every method on every mesh, coarse (dx = R/20) with one
# thread, fine (about 10^7 lattice points) with one and two. Each configuration is its own
# process (its peak RSS is its own); the closed sphere runs before the open ones, whose
# "changed vs closed sphere" reads its classification from $REF. Usage:
#   bench/geometry/run_all.sh [build dir] > results.md
set -eu
BIN=${1:-/tmp/build-sdf}/sdf_compare
REF=$(mktemp -d)
trap 'rm -rf "$REF"' EXIT
MESHES="sphere sphere_hole sphere_pinhole sphere_crack torus box box8"
echo "Host: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
"$BIN" --header
for mesh in $MESHES; do
  for method in ours cgal openvdb; do
    OMP_NUM_THREADS=1 nice -n 10 "$BIN" "$method" "$mesh" coarse "$REF"
  done
done
for threads in 1 2; do
  for mesh in $MESHES; do
    for method in ours cgal openvdb; do
      OMP_NUM_THREADS=$threads nice -n 10 "$BIN" "$method" "$mesh" fine "$REF"
    done
  done
done
echo
"$BIN" --x-face-check
echo
echo "Load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
