#!/usr/bin/env bash
# The risky_bridge recipe over seeds: DPPO-Wang (configs/risky_bridge_wang.toml, not tuned per
# seed) trained on seeds 1..N with one thread each, JOBS at a time (default 2), each evaluated over
# 2000 episodes per beta and checked against the target. Resumable: a trained seed is not trained
# again, an evaluated one not evaluated again, a run trained to fewer iterations than the config's
# continues (--resume) to them. Results (tables, trimmed metrics) go to
# results/risk_testbed/METHOD/seedN/, the target's check to results/risk_testbed/METHOD/summary.txt.
#   experiments/risky_bridge_seeds.sh [SEEDS] [RUN_DIR]     (default 10, runs/risk_testbed)
# CONFIG=FILE METHOD=NAME: the same campaign of a variant of the recipe (a config whose base is
# the recipe's), kept as results/risk_testbed/NAME (default: wang).
set -euo pipefail
cd "$(dirname "$0")/.."
seeds="${1:-10}"
runs="${2:-runs/risk_testbed}"
config="${CONFIG:-configs/risky_bridge_wang.toml}"
method="${METHOD:-wang}"
dppo="${DPPO:-build/dppo}"
jobs="${JOBS:-2}"
source experiments/risky_bridge_run.sh

one_seed() {
  risky_bridge_run "$method" "$config" "$1" "$runs/$method/seed$1"
}

for ((s = 1; s <= seeds; s += jobs)); do
  for ((t = s; t < s + jobs && t <= seeds; ++t)); do one_seed "$t" & done
  wait
done
kept="results/risk_testbed/$method"
python3 experiments/check_risk_table.py "$kept"/seed*/risk_table.json | tee "$kept/summary.txt"
