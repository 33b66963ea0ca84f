#!/usr/bin/env bash
# Installs the Debian 12 packages gridsph needs. Two sets:
#   bash scripts/install_deps.sh --program   what the gridsph program needs to build and run
#                                            (the quick start): compilers, its libraries, the
#                                            live view (GLFW, libepoxy, Dear ImGui, stb, Mesa's
#                                            EGL and software renderer for headless screenshots),
#                                            MPI and parallel HDF5 (HDF5 frames), Assimp (mesh
#                                            files in cases: [[geometry]]), matplotlib for
#                                            `gridsph compare`'s figures, and ccache
#                                            (scripts/build.sh uses it for every build)
#   bash scripts/install_deps.sh             all of the above, and what the tests and benchmarks
#                                            add: GoogleTest, Google Benchmark, python3-vtk9 (read
#                                            output back as ParaView would), hdf5-tools (h5dump),
#                                            Xvfb and xdotool (the windowed view's tests),
#                                            pybind11, the Python headers and NumPy (import
#                                            gridsph: python/, built where pybind11 is found)
#                                            and pytest (its tests)
# Runs apt-get as root, or through sudo for a normal user; installs only what is missing, so a
# second call costs a second. CUDA is optional: when nvcc is present (it is not a Debian package
# here), the CUDA backend can be built too (scripts/build.sh says when it is).
set -euo pipefail
program=(cmake ninja-build g++ pkg-config
         libcli11-dev libtomlplusplus-dev libfmt-dev nlohmann-json3-dev
         libglfw3-dev libepoxy-dev libimgui-dev libstb-dev libegl-dev libgl1-mesa-dri libegl-mesa0
         libopenmpi-dev openmpi-bin libhdf5-openmpi-dev libassimp-dev
         python3-matplotlib ccache)
tests=(libgtest-dev libgmock-dev libbenchmark-dev
       python3-vtk9 hdf5-tools xvfb xauth xdotool
       pybind11-dev python3-dev python3-numpy python3-pytest)
case "${1:-}" in
  --program) pkgs=("${program[@]}") ;;
  "") pkgs=("${program[@]}" "${tests[@]}") ;;
  *) echo "usage: $0 [--program]" >&2; exit 2 ;;
esac
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
missing=()
for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
