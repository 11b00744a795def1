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

source experiments/risky_bridge_run.sh

one_run() {  # name config
  risky_bridge_run "$1" "configs/$2.toml" 1 "$runs/$1" "$results"
}

if [ "${JOBS:-2}" -gt 1 ]; then
  one_run cvar_seed1 risky_bridge_cvar & one_run ppo_seed1 risky_bridge_ppo & wait
else
  one_run cvar_seed1 risky_bridge_cvar && one_run ppo_seed1 risky_bridge_ppo
fi
python3 experiments/check_risk_table.py "$results"/cvar_seed1.json
