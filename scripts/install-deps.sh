#!/usr/bin/env bash
# Installs every build and run dependency of dppo from Debian packages (needs root or sudo).
set -euo pipefail
packages=(
  build-essential cmake ninja-build ccache pkg-config
  libmujoco-dev libqhull-dev          # physics (MuJoCo's CMake config needs qhull)
  libtorch-dev libopenblas0-openmp    # networks; OpenBLAS replaces the slow reference BLAS
  libtomlplusplus-dev libcli11-dev    # configs and command line
  libgtest-dev libbenchmark-dev       # tests and benchmarks
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}"
fi
