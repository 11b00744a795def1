#!/usr/bin/env bash
# The main job: installs dependencies, builds, trains DPPO-Wang on risky_bridge and prints the
# risk table (mean return, fall rate and bridge rate per beta).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out="${1:-runs/risky_bridge_wang}"
if [ -f "$out/latest.pt" ]; then
  echo "$out already holds a run; evaluating it (delete it to train again)"
  build/dppo eval --run "$out" --episodes 500 --out "$out/risk_table.json"
else
  build/dppo train --task risky_bridge --config configs/risky_bridge_wang.toml --out "$out" \
    --eval-episodes 500
fi
