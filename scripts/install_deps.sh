#!/usr/bin/env bash
# Installs the Debian 12 packages gridsph needs to build, test and plot, and those of the live
# view (GLFW, libepoxy, Dear ImGui, stb; Xvfb, Mesa's software renderer and xdotool for its
# tests). Runs apt-get as root, or through sudo for a normal user. CUDA is optional: when nvcc
# is present (it is not a Debian package here), the CUDA backend is built too.
set -euo pipefail
pkgs=(cmake ninja-build g++ pkg-config
      libcli11-dev libtomlplusplus-dev libfmt-dev nlohmann-json3-dev
      libgtest-dev libgmock-dev libbenchmark-dev
      python3-vtk9 python3-matplotlib
      libglfw3-dev libepoxy-dev libimgui-dev libstb-dev xvfb xauth libgl1-mesa-dri libegl-mesa0 xdotool
      libopenmpi-dev openmpi-bin)
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
missing=()
for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi
