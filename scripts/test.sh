#!/usr/bin/env bash
# Installs dependencies, builds, and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
# git keeps the shipped policy, runs in progress and the final checkpoints of runs the docs use:
# at most 40 MiB of checkpoints in the tree (the history keeps the rest)
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  kib=$(git ls-files -z 'results/*.pt' | xargs -0 -r du -k | awk '{s += $1} END {print s + 0}')
  [ "$kib" -le 40960 ] || { echo "results/: $kib KiB of checkpoints, more than 40 MiB" >&2; exit 1; }
fi
ctest --test-dir build --output-on-failure -j 2 "$@"
