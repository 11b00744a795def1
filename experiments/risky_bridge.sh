#!/usr/bin/env bash
# The baselines of the risky_bridge risk table beside DPPO-Wang's ten seeds
# (experiments/risky_bridge_seeds.sh): DPPO-CVaR and PPO (expected-value critic), seed 1 each,
# trained with one thread (both at once; JOBS=1: one after the other) and evaluated over 2000 episodes per
# beta. Resumable like the seeds: done runs are skipped. Tables and every 10th metrics row go to
# results/risky_bridge_baselines/.
#   experiments/risky_bridge.sh [RUN_DIR]      (default runs/experiments/risky_bridge)
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-runs/experiments/risky_bridge}"
results=results/risky_bridge_baselines
dppo="${DPPO:-build/dppo}"
mkdir -p "$runs" "$results"

one_run() {  # name config
  local name=$1 config=configs/$2.toml dir="$runs/$1"
  [ -f "$results/$name.json" ] && return 0
  $dppo train --config "$config" --set seed=1 --threads 1 --out "$dir" \
    $([ -f "$dir/latest.pt" ] && echo --resume) > "$runs/$name.log"
  awk 'NR % 10 == 0' "$dir/metrics.jsonl" > "$results/$name.metrics.jsonl"
  $dppo eval --checkpoint "$dir/latest.pt" --episodes 2000 --threads 1 \
    --out "$results/$name.json.tmp" > /dev/null
  mv "$results/$name.json.tmp" "$results/$name.json"
}

if [ "${JOBS:-2}" -gt 1 ]; then
  one_run cvar_seed1 risky_bridge_cvar & one_run ppo_seed1 risky_bridge_ppo & wait
else
  one_run cvar_seed1 risky_bridge_cvar && one_run ppo_seed1 risky_bridge_ppo
fi
python3 experiments/check_risk_table.py "$results"/cvar_seed1.json
