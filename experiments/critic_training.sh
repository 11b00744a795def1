#!/usr/bin/env bash
# The critic issue's part 2: the training distribution changed so that the critic meets tall
# steps where a failed attempt is a fall, one change at a time, each fine-tuned from the
# refusal study's start (the alive-x2 policy, results/locomotion_rough/wang_alive2, iteration
# 1575) on three seeds (docs/experiments/critic_at_the_step.md).
#   experiments/critic_training.sh train VARIANT   fine-tune (or continue) every seed in SEEDS
#                                                  to ITERATIONS, kept after each run in
#                                                  results/critic_training/VARIANT/seedN/
#   experiments/critic_training.sh eval VARIANT    step-up at 27 and 41 cm at every 50th
#                                                  checkpoint (checkpoints/step_up_N.json), the
#                                                  height sweep and the course at the last
#                                                  (step_up.json, course.json: their
#                                                  critic_probes are the critic's calibration)
#   experiments/critic_training.sh save VARIANT    keep runs stopped midway (Ctrl-C keeps their
#                                                  last iteration), so that `train` continues them
#                                                  on another machine
# VARIANT: tall_steps (2 of the 20 columns tall-step tiles, walls of 0.15-0.60 m at every level,
# taken from stairs up and discrete obstacles; forward commands up to 1.2 m/s, the test's speed);
# sees_beta (tall_steps with a critic that sees beta, trained from scratch with the start's
# config, since a fine-tune leaves the beta input at its zero weight).
# Environment: SEEDS (default "1 2 3"), ITERATIONS (default 1775: 200 past the start; sees_beta
# 1375, the shipped policy's budget from scratch), JOBS (runs
# at a time, default 2), THREADS (per run, default 1), DPPO (build/dppo).
set -euo pipefail
cd "$(dirname "$0")/.."
source experiments/lib.sh
action="${1:?usage: experiments/critic_training.sh train|eval|save VARIANT}"
variant="${2:?VARIANT: tall_steps}"
tall_steps=(--set 'locomotion.terrain.proportions=[0.1,0.1,0.2,0.2,0.1,0,0.1,0.1,0,0.1]'
  --set 'locomotion.commands.lin_vel_x=[-1.0,1.2]')
start="results/locomotion_rough/wang_alive2"
start_iteration=1575
default_iterations=1775
eval_every=50
case "$variant" in
  tall_steps) settings=("${tall_steps[@]}") ;;
  sees_beta)
    settings=("${tall_steps[@]}" --set policy.critic_sees_beta=true)
    start="" start_iteration=0 default_iterations=1375 eval_every=250 ;;
  *) echo "unknown VARIANT '$variant' (tall_steps, sees_beta)" >&2; exit 2 ;;
esac
dppo="${DPPO:-build/dppo}"
iterations="${ITERATIONS:-$default_iterations}"
seeds="${SEEDS:-1 2 3}"
jobs="${JOBS:-2}"

train_seed() {
  local run="runs/experiments/critic_training/$variant/seed$1"
  local kept="results/critic_training/$variant/seed$1"
  restore_run "$run" "$kept"
  if [ -f "$run/latest.pt" ]; then
    [ "$(last_iteration "$run/metrics.jsonl")" -ge "$iterations" ] && { echo "done: $run"; return; }
    begin=(--resume)
  elif [ -n "$start" ]; then
    begin=(--start-from "$start/latest.pt" --set "seed=$1" "${settings[@]}")
  else
    begin=(--config configs/rough/dppo_wang_alive2.toml --set "seed=$1" "${settings[@]}")
  fi
  mkdir -p "$run"
  $dppo train "${begin[@]}" --out "$run" --set runner.iterations="$iterations" \
    --set runner.save_interval=50 --threads "${THREADS:-1}" >> "$run.log" 2>&1
  keep_run "$run" "$kept" "$start_iteration"
}

eval_seed() {
  local run="runs/experiments/critic_training/$variant/seed$1"
  local kept="results/critic_training/$variant/seed$1"
  [ -f "$kept/latest.pt" ] || { echo "no run kept in $kept" >&2; return 1; }
  stepup_checkpoints "$dppo" "$run" "$kept" "$start_iteration" "$eval_every"
  final_tables "$dppo" "$kept"
}

case "$action" in
  train)
    for seed in $seeds; do
      while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
      train_seed "$seed" &
    done
    wait ;;
  eval) for seed in $seeds; do eval_seed "$seed"; done ;;
  save)
    for seed in $seeds; do
      run="runs/experiments/critic_training/$variant/seed$seed"
      [ -f "$run/latest.pt" ] && keep_run "$run" "results/critic_training/$variant/seed$seed" \
        "$start_iteration"
    done ;;
  *) echo "usage: experiments/critic_training.sh train|eval|save VARIANT" >&2; exit 2 ;;
esac
