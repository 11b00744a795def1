#!/usr/bin/env bash
# Flat-ground learning benchmark: trains DPPO-Wang (configs/locomotion_flat.toml, 2 threads),
# evaluates every saved checkpoint at beta = 0 with the paper's protocol (1 m/s forward,
# deterministic, no noise) and prints the training wall time until the target
# (mean linear-velocity error <= 0.2 m/s, <= 5% early terminations) is first met.
#   experiments/locomotion_flat.sh [RUN_DIR]     (default runs/experiments/locomotion_flat)
set -euo pipefail
cd "$(dirname "$0")/.."
run="${1:-runs/experiments/locomotion_flat}"
dppo=build/dppo
if [ ! -f "$run/latest.pt" ]; then
  $dppo train --config configs/locomotion_flat.toml --out "$run"
fi
mkdir -p "$run/eval"
for checkpoint in "$run"/checkpoint_*.pt; do
  it="${checkpoint##*_}"
  it="${it%.pt}"
  json="$run/eval/beta0_it$it.json"
  [ -f "$json" ] || $dppo eval --checkpoint "$checkpoint" --episodes 72 --betas=0 --out "$json" \
    > /dev/null
done
python3 experiments/time_to_target.py "$run"
