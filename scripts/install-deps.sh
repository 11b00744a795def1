#!/usr/bin/env bash
# Installs every build and run dependency of dppo from Debian packages (needs root or sudo).
set -euo pipefail
packages=(
  build-essential cmake ninja-build ccache pkg-config
  libmujoco-dev libqhull-dev          # physics (MuJoCo's CMake config needs qhull)
  libtorch-dev libopenblas0-openmp    # networks; OpenBLAS replaces the slow reference BLAS
  libgloo-dev                         # distributed training (c10d ProcessGroupGloo's headers)
  libtomlplusplus-dev libcli11-dev    # configs and command line
  nlohmann-json3-dev                  # JSON (tables, metrics, metadata)
  libonnx-dev libprotobuf-dev         # ONNX export and its checker
  protobuf-compiler libboost-dev      # TensorBoard event messages (protoc), CRC-32C (Boost.CRC)
  python3-protobuf python3-crc32c     # the tests read event files back independently
  chromium                            # the report page is checked in a headless browser
  clang-14 libclang-rt-14-dev         # libFuzzer with ASan / UBSan for the loaders (fuzz/)
  python3-torch                       # the export tests load TorchScript in Python too; the
                                      # Python module exchanges tensors with it (same LibTorch)
  pybind11-dev python3-dev            # the Python module `dppo` (python/)
  python3-numpy python3-pytest        # its arrays and its tests
  python3-hypothesis                  # the API fuzz (tests/python/test_fuzz.py)
  python3-matplotlib                  # dppo report and experiments/ draw figures
  libgtest-dev libbenchmark-dev       # tests and benchmarks
  libglfw3-dev libegl-dev libgl-dev   # dppo play (window) and dppo record (no display)
  libegl-mesa0 libgl1-mesa-dri        # software OpenGL where there is no GPU
  ffmpeg xvfb xauth                   # record's video encoder; a virtual display for tests
)
sudo_cmd=""
[ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}"
fi

# onnxruntime-node: an ONNX evaluator independent of dppo, for the export parity test
# (--ignore-scripts skips an optional download; the package carries its CPU binary)
if ! command -v npm >/dev/null; then
  $sudo_cmd apt-get install -y -qq nodejs npm
fi
node_dir="$(dirname "$0")/../.deps/node"
if [ ! -d "$node_dir/node_modules/onnxruntime-node" ]; then
  mkdir -p "$node_dir"
  npm install --silent --no-audit --no-fund --ignore-scripts --prefix "$node_dir" onnxruntime-node
fi
