#!/usr/bin/env bash
# Configures and builds dppo into build/ (Release, ccache when present).
set -euo pipefail
cd "$(dirname "$0")/.."
launcher=()
# ccache with the sloppiness its manual asks for precompiled headers (CMakeLists.txt adds
# -fpch-preprocess)
sloppiness=pch_defines,time_macros,include_file_mtime,include_file_ctime
command -v ccache >/dev/null &&
  launcher=("-DCMAKE_CXX_COMPILER_LAUNCHER=/usr/bin/env;CCACHE_SLOPPINESS=$sloppiness;ccache")
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
cmake --build build -j "${DPPO_BUILD_JOBS:-2}"
