#!/usr/bin/env bash
# The kept step-up tables again inside training's command range (commands are drawn in [-1, 1]
# m/s; the kept tables ran at 1.2 m/s): 27 and 41 cm at 1.0 and 0.8 m/s, mean and drawn actions,
# 40 trials, beta -1.5 / 0 / +1.5, a start seed (7) no other table uses, for the shipped policy
# and the refusal study's and critic training's kept final checkpoints. Each table is skipped when
# it is newer than its checkpoint:
#   experiments/step_up_in_range.sh            # results/step_up_in_range/NAME/SPEED_ACTIONS.json
#   experiments/step_up_in_range_table.py      # the table of docs/experiments/step_up_and_course.md
set -euo pipefail
cd "$(dirname "$0")/.."
source experiments/lib.sh
dppo="${DPPO:-build/dppo}"
# (tall_steps_seed2 and tall_steps_seed3 were measured the same way from the tall-step seeds 2 and
# 3, whose checkpoints left the tree to keep it within its budget: `git show bc091e1:PATH`)
checkpoints=(
  "shipped results/locomotion_rough/wang/latest.pt"
  "alive2 results/locomotion_rough/wang_alive2/latest.pt"
  "f80 results/refusal_study/f80/seed1/latest.pt"
  "tall_steps_seed1 results/critic_training/tall_steps/seed1/latest.pt"
  "sees_beta results/critic_training/sees_beta/seed1/latest.pt"
)
for entry in "${checkpoints[@]}"; do
  read -r name checkpoint <<< "$entry"
  mkdir -p "results/step_up_in_range/$name"
  for speed in 1.0 0.8; do
    for actions in mean drawn; do
      out="results/step_up_in_range/$name/${speed}ms_$actions.json"
      stale "$out" "$checkpoint" || continue
      stochastic=()
      [ "$actions" = drawn ] && stochastic=(--stochastic)
      $dppo stepup --checkpoint "$checkpoint" --heights 0.27,0.41 --betas=-1.5,0,1.5 --trials 40 \
        --speed "$speed" --seed 7 "${stochastic[@]}" --threads "${THREADS:-1}" --out "$out.tmp" \
        > /dev/null && mv "$out.tmp" "$out"
      echo "$out"
    done
  done
done
