#!/usr/bin/env bash
# The main job: installs dependencies, builds, trains a risk-aware DPPO-Wang quadruped policy and
# prints its evaluation table (return, early terminations, velocity error per beta).
#   scripts/main.sh [flat|rough|risky_bridge] [RUN_DIR]
# flat (default): configs/locomotion_flat.toml, about 35 minutes on 2 cores;
# rough: configs/locomotion_rough.toml, several hours; risky_bridge: the 4-minute risk testbed.
set -euo pipefail
cd "$(dirname "$0")/.."
variant="${1:-flat}"
case "$variant" in
  flat | rough) config="configs/locomotion_$variant.toml" ;;
  risky_bridge) config="configs/risky_bridge_wang.toml" ;;
  *) echo "usage: scripts/main.sh [flat|rough|risky_bridge] [RUN_DIR]" >&2; exit 2 ;;
esac
out="${2:-runs/$variant}"
scripts/install-deps.sh
scripts/build.sh
# an interrupted run (Ctrl-C, kill) continues where it stopped; a finished one is evaluated again
if [ -f "$out/latest.pt" ]; then
  build/dppo train --resume --out "$out" --eval-episodes 500
else
  build/dppo train --config "$config" --out "$out" --eval-episodes 500
fi
