#!/usr/bin/env bash
# The paper's robot: ANYbotics' URDF with legged_gym's ANYdrive actuator network (the default of
# every locomotion task), trained and measured as the runs kept before it were, across sessions
# and machines. Every stage continues where the last session stopped and is skipped when done:
#   experiments/anymal_c.sh train   the runs in order: rough DPPO-Wang seed 1 to 1500 iterations
#                                   (legged_gym's rough budget), seed 2 to 300 (experiment B's),
#                                   flat DPPO-Wang and PPO seed 1 (experiment A's row), then
#                                   the training variants: rough seed 1 fine-tuned under
#                                   configs/anymal_c/NAME.toml (armature seeds 1-2,
#                                   armature_fall5 seed 1, the control `continued` seed 1) to
#                                   VARIANT_ITERATIONS (default 1750: 250 past the start)
#   experiments/anymal_c.sh save    keep every run in results/anymal_c/ (latest checkpoint,
#                                   config, every 10th metrics row)
#   experiments/anymal_c.sh eval    the step-up at 27 / 41 cm and the obstacle course inside the
#                                   training distribution (1.0 m/s; commands are drawn in
#                                   [-1, 1] m/s), 40 trials, beta -1.5 / 0 / +1.5, mean and drawn
#                                   actions (and mean actions again with 160 trials from start
#                                   seed 8); the risk sweep of each finished run
# Runs go to runs/experiments/anymal_c/TERRAIN/METHOD/seedN (a run directory that is gone is
# restored from results/anymal_c/ first). THREADS (default 2) threads per run.
set -euo pipefail
cd "$(dirname "$0")/.."
source experiments/lib.sh
export ROBOT=anymal_c  # method_config: the recipe as it is, no pin to the old robot
action="${1:-train}"
dppo="${DPPO:-build/dppo}"
threads="${THREADS:-2}"
runs=runs/experiments/anymal_c
kept=results/anymal_c

# TERRAIN METHOD SEED ITERATIONS, in the order they train
stages=(
  "rough dppo_wang 1 1500"
  "rough dppo_wang 2 300"
  "flat dppo_wang 1 0"
  "flat ppo 1 0"
)
# the training variants: NAME SEED, a fine-tune of rough seed 1 under configs/anymal_c/NAME.toml
# with its own SEED (episodes and minibatches; the start is the same)
variants=("armature 1" "armature_fall5 1" "armature 2" "continued 1")
variant_start=1500  # rough seed 1's last iteration: a variant's own rows come after it
variant_iterations="${VARIANT_ITERATIONS:-1750}"

# train_stage TERRAIN METHOD SEED ITERATIONS (0: the recipe's own)
train_stage() {
  local terrain="$1" method="$2" seed="$3" iterations="$4"
  local run="$runs/$terrain/$method/seed$seed" keep="$kept/$terrain/$method/seed$seed"
  restore_run "$run" "$keep"
  local extra=(--set "seed=$seed")
  [ "$iterations" -gt 0 ] && extra+=(--set "runner.iterations=$iterations")
  if [ -f "$run/latest.pt" ]; then
    local target
    target=$(python3 -c 'import sys, tomllib; print(tomllib.load(open(sys.argv[1], "rb"))["runner"]["iterations"])' "$run/config.toml")
    [ "$(last_iteration "$run/metrics.jsonl")" -ge "$target" ] && return 0
    $dppo train --resume --out "$run" --threads "$threads"
  else
    # shellcheck disable=SC2046  # method_config prints --config FILE pairs
    $dppo train $(method_config "$terrain" "$method") "${extra[@]}" --out "$run" \
      --threads "$threads"
  fi
  keep_run "$run" "$keep"
}

# train_variant NAME SEED: rough seed 1 fine-tuned under configs/anymal_c/NAME.toml (a fresh
# optimiser), or continued where it stopped; skipped once its kept metrics reach the iterations
# (a finished variant may be kept without its checkpoint)
train_variant() {
  local run="$runs/rough/$1/seed$2" keep="$kept/rough/$1/seed$2"
  variant_done "$1" "$2" && return 0
  restore_run "$run" "$keep"
  if [ -f "$run/latest.pt" ]; then
    $dppo train --resume --out "$run" --threads "$threads" \
      --set runner.iterations="$variant_iterations"
  else
    $dppo train --start-from "$kept/rough/dppo_wang/seed1/latest.pt" \
      --config "configs/anymal_c/$1.toml" --set seed="$2" \
      --set runner.iterations="$variant_iterations" --out "$run" --threads "$threads"
  fi
  keep_run "$run" "$keep" "$variant_start"
}

# measure KEEP NAME COMMAND ARGS...: `dppo COMMAND` on KEEP's checkpoint into KEEP/NAME.json,
# unless that table is newer than the checkpoint (a failure is reported and the others go on)
measure() {
  local keep="$1" out="$1/$2.json" command="$3"
  shift 3
  stale "$out" "$keep/latest.pt" || return 0
  { $dppo "$command" --checkpoint "$keep/latest.pt" "$@" --out "$out.tmp" > /dev/null &&
    mv "$out.tmp" "$out"; } || echo "dppo $command failed: $out not measured" >&2
}

# eval_run TERRAIN METHOD SEED: the tables of a kept run, each unless newer than its checkpoint
eval_run() {
  local keep="$kept/$1/$2/seed$3"
  [ -f "$keep/latest.pt" ] || return 0
  local per_tile=()
  [ "$1" = rough ] && per_tile=(--set locomotion.eval_robots_per_tile=1)
  measure "$keep" risk_table eval --episodes 200 "${per_tile[@]}"
  [ "$1" = rough ] || return 0
  local trials=('--betas=-1.5,0,1.5' --speed 1.0 --threads "$threads") actions stochastic
  for actions in mean drawn; do
    stochastic=()
    [ "$actions" = drawn ] && stochastic=(--stochastic)
    measure "$keep" "step_up_1.0ms_$actions" stepup --heights 0.27,0.41 "${trials[@]}" \
      --trials 40 --seed 7 "${stochastic[@]}"
    measure "$keep" "course_1.0ms_$actions" course "${trials[@]}" --trials 40 --seed 7 \
      "${stochastic[@]}"
  done
  # a second look at the paper's evaluation: 160 trials a cell from another start seed
  measure "$keep" step_up_1.0ms_mean160 stepup --heights 0.27,0.41 "${trials[@]}" --trials 160 \
    --seed 8
}

# variant_done NAME SEED: the variant's kept metrics reach the iterations asked for
variant_done() {
  [ "$(last_iteration "$kept/rough/$1/seed$2/metrics.jsonl")" -ge "$variant_iterations" ]
}

case "$action" in
  train)
    for stage in "${stages[@]}"; do
      # shellcheck disable=SC2086
      train_stage $stage
    done
    # VARIANTS (default all: "NAME SEED" pairs, comma-separated) picks some, e.g. to train them
    # side by side
    IFS=, read -r -a picked <<< "${VARIANTS:-$(IFS=,; echo "${variants[*]}")}"
    for variant in "${picked[@]}"; do
      # shellcheck disable=SC2086  # NAME SEED
      train_variant $variant
    done
    ;;
  save)
    for stage in "${stages[@]}"; do
      read -r terrain method seed _ <<< "$stage"
      run="$runs/$terrain/$method/seed$seed"
      [ -f "$run/latest.pt" ] && keep_run "$run" "$kept/$terrain/$method/seed$seed"
    done
    for variant in "${variants[@]}"; do
      read -r name seed <<< "$variant"
      run="$runs/rough/$name/seed$seed"
      [ -f "$run/latest.pt" ] && keep_run "$run" "$kept/rough/$name/seed$seed" "$variant_start"
    done
    ;;
  eval)
    for stage in "${stages[@]}"; do
      read -r terrain method seed _ <<< "$stage"
      eval_run "$terrain" "$method" "$seed"
    done
    for variant in "${variants[@]}"; do
      read -r name seed <<< "$variant"
      variant_done "$name" "$seed" && eval_run rough "$name" "$seed"
    done
    ;;
  *)
    echo "usage: experiments/anymal_c.sh train|save|eval" >&2
    exit 2
    ;;
esac
