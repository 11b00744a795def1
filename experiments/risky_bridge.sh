#!/usr/bin/env bash
# Risk table of the risky_bridge testbed: DPPO-Wang (3 seeds), DPPO-CVaR and PPO, each trained
# with one thread (two runs at a time on a 2-core machine), evaluated over 2000 episodes per beta.
#   experiments/risky_bridge.sh [OUT_DIR]      (default runs/experiments/risky_bridge)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-runs/experiments/risky_bridge}"
mkdir -p "$out"
dppo=build/dppo

train() {  # name config seed
  local dir="$out/$1"
  [ -f "$dir/latest.pt" ] && return 0
  /usr/bin/time -f "$1 wall %e s" $dppo train --config "configs/$2.toml" --set seed="$3" \
    --threads 1 --out "$dir" > "$out/$1.log" 2>> "$out/times.txt"
}

train wang_seed1 risky_bridge_wang 1 & train wang_seed2 risky_bridge_wang 2 & wait
train wang_seed3 risky_bridge_wang 3 & train cvar_seed1 risky_bridge_cvar 1 & wait
train ppo_seed1 risky_bridge_ppo 1
cat "$out/times.txt"

for run in wang_seed1 wang_seed2 wang_seed3 cvar_seed1 ppo_seed1; do
  $dppo eval --run "$out/$run" --episodes 2000 --out "$out/$run.json" | tail -n +2
done
python3 experiments/check_risk_table.py "$out"/wang_seed*.json "$out"/cvar_seed1.json
