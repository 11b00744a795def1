#!/usr/bin/env bash
# The risky_bridge recipe over seeds: DPPO-Wang (configs/risky_bridge_wang.toml, not tuned per
# seed) trained on seeds 1..N with one thread each, JOBS at a time (default 2), each evaluated over 2000
# episodes per beta and checked against the target. Resumable: a trained seed is not trained
# again, an evaluated one not evaluated again, a run trained to fewer iterations than the config's
# continues (--resume) to them. Results (tables, trimmed metrics) go to
# results/risky_bridge_seeds/.
#   experiments/risky_bridge_seeds.sh [SEEDS] [RUN_DIR]     (default 10, runs/risky_bridge_seeds)
set -euo pipefail
cd "$(dirname "$0")/.."
seeds="${1:-10}"
runs="${2:-runs/risky_bridge_seeds}"
results=results/risky_bridge_seeds
dppo="${DPPO:-build/dppo}"
jobs="${JOBS:-2}"
config=configs/risky_bridge_wang.toml
iterations=$(python3 -c 'import sys, tomllib
print(tomllib.load(open(sys.argv[1], "rb"))["runner"]["iterations"])' "$config")
mkdir -p "$runs" "$results"

one_seed() {
  local s=$1 dir="$runs/wang_seed$1"
  [ -f "$results/wang_seed$s.json" ] && return 0  # evaluated (possibly on another machine)
  if [ ! -f "$dir/checkpoint_$iterations.pt" ]; then
    local resume=""
    [ -f "$dir/latest.pt" ] && resume="--resume"
    $dppo train --config "$config" --set seed="$s" --threads 1 \
      --out "$dir" $resume > "$runs/wang_seed$s.log"
  fi
  # every 10th iteration of the metrics is enough to draw the training curve
  awk 'NR % 10 == 0' "$dir/metrics.jsonl" > "$results/wang_seed$s.metrics.jsonl"
  $dppo eval --checkpoint "$dir/checkpoint_$iterations.pt" --episodes 2000 --threads 1 \
    --out "$results/wang_seed$s.json.tmp" > /dev/null
  mv "$results/wang_seed$s.json.tmp" "$results/wang_seed$s.json"
}

for ((s = 1; s <= seeds; s += jobs)); do
  for ((t = s; t < s + jobs && t <= seeds; ++t)); do one_seed "$t" & done
  wait
done
python3 experiments/check_risk_table.py "$results"/wang_seed*.json | tee "$results/summary.txt"
