#!/usr/bin/env bash
# Experiment A of the paper: the algorithms and the Table I ablations on the quadruped, with one
# sample budget (the configs share envs x steps; ITERATIONS sets the count), kept in results/ so
# that runs continue on another machine:
#   experiments/algorithm_comparison.sh train  TERRAIN [METHOD...]  train (or continue) each
#       METHOD x seed in SEEDS to ITERATIONS, keep it in results/ after every run; done runs are
#       skipped
#   experiments/algorithm_comparison.sh eval   TERRAIN [METHOD...]  evaluate every numbered
#       checkpoint and the last at the neutral beta (deterministic actions, the original reward;
#       STOCHASTIC=1: the last checkpoint with actions drawn as in training, itN_sampled.json)
#   experiments/algorithm_comparison.sh sweep  TERRAIN [METHOD...]  the risk sweep of the last
#       checkpoint at the method's betas (experiment B, the paper's Figure 5): METHOD/seedS/
#       risk_table.json, EPISODES episodes per beta (on rough terrain one robot per tile)
#   experiments/algorithm_comparison.sh save   TERRAIN [METHOD...]  keep runs stopped midway
#   experiments/algorithm_comparison.sh table  TERRAIN              the comparison table
# TERRAIN: flat | rough (configs/locomotion_TERRAIN.toml with configs/methods/METHOD.toml, or a
# terrain's own variant configs/TERRAIN/METHOD.toml: lib.sh's method_config).
# METHOD defaults to dppo ppo dsac.
# Environment: SEEDS (default "1 2 3"), ITERATIONS (default 150: the budget of
# docs/experiments/experiment_a.md), EPISODES (default 100), JOBS (runs at a time, default 2, each with
# THREADS threads, default 2 / JOBS, which evaluations use too; a run's output goes to its run
# directory's train.log), DPPO
# (the binary, default build/dppo).
set -euo pipefail
cd "$(dirname "$0")/.."
source experiments/lib.sh
action="${1:?usage: experiments/algorithm_comparison.sh train|eval|sweep|save|table TERRAIN [METHOD...]}"
terrain="${2:?terrain: flat | rough}"
shift 2
methods=("$@")
[ ${#methods[@]} -gt 0 ] || methods=(dppo ppo dsac)
seeds="${SEEDS:-1 2 3}"
iterations="${ITERATIONS:-150}"
episodes="${EPISODES:-100}"
jobs="${JOBS:-2}"
threads="${THREADS:-$((2 / jobs > 0 ? 2 / jobs : 1))}"
dppo="${DPPO:-build/dppo}"
# every evaluation's episodes and threads; on rough terrain one robot per tile, so that the
# episodes cover every level and type
eval_options=(--episodes "$episodes" --threads "$threads")
[ "$terrain" = rough ] && eval_options+=(--set locomotion.eval_robots_per_tile=1)
runs="runs/experiments/algorithm_comparison/$terrain"
kept="results/algorithm_comparison/$terrain"

train_one() {
  local method="$1" seed="$2"
  local run="$runs/$method/seed$seed" keep="$kept/$method/seed$seed"
  restore_run "$run" "$keep"
  if [ ! -f "$run/latest.pt" ] && [ "$(last_iteration "$keep/metrics.jsonl")" -ge "$iterations" ]; then
    echo "done: $keep (kept without its checkpoint)"
    return
  fi
  if [ -f "$run/latest.pt" ]; then
    [ "$(last_iteration "$run/metrics.jsonl")" -ge "$iterations" ] && { echo "done: $run"; return; }
    $dppo train --resume --out "$run" --set "runner.iterations=$iterations" \
      --set "env.num_threads=$threads" --set "runner.torch_threads=$threads"
  else
    local config
    config=$(method_config "$terrain" "$method")
    # shellcheck disable=SC2086  # config is --config FILE [--config FILE]
    $dppo train $config --set "seed=$seed" \
      --set "runner.iterations=$iterations" --set "env.num_threads=$threads" \
      --set "runner.torch_threads=$threads" --out "$run"
  fi
  keep_run "$run" "$keep"
}

eval_one() {  # learning curve of the evaluation return: every numbered checkpoint, and the last
  local method="$1" seed="$2"
  local run="$runs/$method/seed$seed" keep="$kept/$method/seed$seed"
  restore_run "$run" "$keep"
  [ -f "$run/config.toml" ] || return 0  # never trained
  mkdir -p "$keep/eval"
  local neutral
  neutral="--betas=$(python3 experiments/neutral_beta.py "$run/config.toml")"
  if [ "${STOCHASTIC:-0}" = 1 ]; then  # the last checkpoint, actions drawn as in training
    local json="$keep/eval/it$(last_iteration "$run/metrics.jsonl")_sampled.json"
    [ -f "$json" ] || $dppo eval --checkpoint "$run/latest.pt" --stochastic "$neutral" \
      "${eval_options[@]}" --out "$json" > /dev/null
    return 0
  fi
  for checkpoint in "$run"/checkpoint_*.pt "$run/latest.pt"; do
    [ -f "$checkpoint" ] || continue
    local it="${checkpoint##*_}"
    it="${it%.pt}"
    [ "$checkpoint" = "$run/latest.pt" ] && it="$(last_iteration "$run/metrics.jsonl")"
    local json="$keep/eval/it$it.json"
    [ -f "$json" ] || $dppo eval --checkpoint "$checkpoint" "$neutral" "${eval_options[@]}" \
      --out "$json" > /dev/null
  done
}

sweep_one() {  # the risk sweep (every beta the method reports) of the last checkpoint
  local method="$1" seed="$2"
  local run="$runs/$method/seed$seed" keep="$kept/$method/seed$seed"
  local table="$keep/risk_table.json"
  restore_run "$run" "$keep"
  [ -f "$table" ] && return 0
  $dppo eval --checkpoint "$run/latest.pt" "${eval_options[@]}" --out "$table.tmp" > /dev/null
  mv "$table.tmp" "$table"
}

# every method x seed, JOBS at a time (training) or one at a time (evaluation); fails if one does
each_run() {
  local command="$1" parallel="$2" failed=0
  for seed in $seeds; do
    for method in "${methods[@]}"; do
      if [ "$parallel" -le 1 ]; then
        "$command" "$method" "$seed"
        continue
      fi
      while [ "$(jobs -rp | wc -l)" -ge "$parallel" ]; do wait -n || failed=1; done
      mkdir -p "$runs/$method/seed$seed"
      "$command" "$method" "$seed" > "$runs/$method/seed$seed/train.log" 2>&1 &
      echo "started $method seed $seed (log: $runs/$method/seed$seed/train.log)"
    done
  done
  while [ "$(jobs -rp | wc -l)" -gt 0 ]; do wait -n || failed=1; done
  return "$failed"
}

case "$action" in
  train) each_run train_one "$jobs" ;;
  eval) each_run eval_one 1 ;;
  sweep) each_run sweep_one 1 ;;
  save)
    for seed in $seeds; do
      for method in "${methods[@]}"; do
        if [ -f "$runs/$method/seed$seed/latest.pt" ]; then
          keep_run "$runs/$method/seed$seed" "$kept/$method/seed$seed"
        fi
      done
    done
    ;;
  table) /usr/bin/python3 experiments/comparison_table.py "$kept" ;;
  *) echo "unknown action '$action' (train, eval, sweep, save, table)" >&2; exit 2 ;;
esac
