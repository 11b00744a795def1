#!/usr/bin/env bash
# Rough-terrain run: trains DPPO-Wang on legged_gym's terrain mix (configs/locomotion_rough.toml,
# 2 threads; interrupt and run again to resume), then evaluates the last checkpoint with the
# paper's protocol, one robot on each of the 200 tiles, for beta in {-1.5, -0.5, 0, 0.5, 1.5}.
# Terrain level and return over wall time are in RUN_DIR/metrics.jsonl
# (episode/terrain_level, mean_return, elapsed_s).
#   experiments/locomotion_rough.sh [RUN_DIR]    (default runs/experiments/locomotion_rough)
set -euo pipefail
cd "$(dirname "$0")/.."
run="${1:-runs/experiments/locomotion_rough}"
if [ -f "$run/latest.pt" ]; then
  build/dppo train --resume --out "$run"
else
  build/dppo train --config configs/locomotion_rough.toml --out "$run"
fi
build/dppo eval --run "$run" --episodes 200 --set locomotion.eval_robots_per_tile=1 \
  --out "$run/risk_table.json"
