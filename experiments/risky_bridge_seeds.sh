#!/usr/bin/env bash
# The risky_bridge recipe over seeds: DPPO-Wang (configs/risky_bridge_wang.toml, not tuned per
# seed) trained on seeds 1..N with one thread each, JOBS at a time (default 2), each evaluated over 2000
# episodes per beta and checked against the target. Resumable: a trained seed is not trained
# again, an evaluated one not evaluated again, a run trained to fewer iterations than the config's
# continues (--resume) to them. Results (tables, trimmed metrics) go to
# results/risky_bridge_seeds/.
#   experiments/risky_bridge_seeds.sh [SEEDS] [RUN_DIR]     (default 10, runs/risky_bridge_seeds)
# CONFIG=FILE RESULTS=DIR: the same campaign of a variant of the recipe (a config whose base is
# the recipe's), its tables in DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
seeds="${1:-10}"
runs="${2:-runs/risky_bridge_seeds}"
config="${CONFIG:-configs/risky_bridge_wang.toml}"
results="${RESULTS:-results/risky_bridge_seeds}"
dppo="${DPPO:-build/dppo}"
jobs="${JOBS:-2}"
mkdir -p "$runs" "$results"
source experiments/risky_bridge_run.sh

one_seed() {
  risky_bridge_run "wang_seed$1" "$config" "$1" "$runs/wang_seed$1" "$results"
}

for ((s = 1; s <= seeds; s += jobs)); do
  for ((t = s; t < s + jobs && t <= seeds; ++t)); do one_seed "$t" & done
  wait
done
python3 experiments/check_risk_table.py "$results"/wang_seed*.json | tee "$results/summary.txt"
