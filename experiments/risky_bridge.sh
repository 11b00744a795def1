#!/usr/bin/env bash
# The baselines of the risky_bridge risk table beside DPPO-Wang's ten seeds
# (experiments/risky_bridge_seeds.sh): DPPO-CVaR and PPO (expected-value critic), seed 1 each,
# trained with one thread (both at once; JOBS=1: one after the other) and evaluated over 2000
# episodes per beta. Resumable like the seeds: done runs are skipped. Tables and every 10th
# metrics row go to results/risk_testbed/{cvar,ppo}/seed1/.
#   experiments/risky_bridge.sh [RUN_DIR]      (default runs/risk_testbed)
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-runs/risk_testbed}"
dppo="${DPPO:-build/dppo}"
source experiments/risky_bridge_run.sh

one_run() {  # method config
  risky_bridge_run "$1" "configs/$2.toml" 1 "$runs/$1/seed1"
}

if [ "${JOBS:-2}" -gt 1 ]; then
  one_run cvar risky_bridge_cvar & one_run ppo risky_bridge_ppo & wait
else
  one_run cvar risky_bridge_cvar && one_run ppo risky_bridge_ppo
fi
python3 experiments/check_risk_table.py results/risk_testbed/cvar/seed1/risk_table.json
