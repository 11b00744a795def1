#!/usr/bin/env bash
# The refusal on a weaker robot: the alive-x2 rough policy (results/locomotion_rough/wang_alive2,
# iteration 1575) fine-tuned on a robot for which trying a tall step is dangerous, and measured on
# the step-up test on that robot (docs/experiments/refusal_study.md).
#   experiments/weak_robot.sh train NAME   fine-tune (or continue) to ITERATIONS; kept in
#                                          results/refusal_study/NAME/seedN/ (latest checkpoint,
#                                          config, every 10th metrics row)
#   experiments/weak_robot.sh eval NAME    step-up table at 27 and 41 cm (40 trials, 1.2 m/s) at
#                                          every 50th iteration the run dir holds and not yet
#                                          measured (checkpoints/step_up_IT.json), and the 10-50 cm
#                                          height sweep and the obstacle course (40 trials) at
#                                          the last (step_up.json, course.json)
# NAME: t45 (torque limit 45 N m instead of 80) | v12 (a motor's torque-speed line: the driving
# torque falls linearly from 80 N m at rest to 0 at 12 rad/s): both resume a copy of the start
# (its optimiser state goes on) | t45s (45 N m, a new run with `dppo train --start-from`: a fresh
# optimiser) | t45b (as t45s, and the critic sees beta: policy.critic_sees_beta, its weight on
# beta starting at zero) | t45p (as t45s, and a fall costs every beta its expected value, not
# its distorted one: ppo.terminal_premium) | p80 (as t45p on the unchanged 80 N m robot, which
# climbs 41 cm: a fall dearer to the averse robot and cheaper to the seeking one where trying
# is a choice rather than beyond the robot) | f80 (as p80, and a fall pays
# locomotion.rewards.termination = -5, more than the expected value it loses there, about 3:
# a low mode of the return distribution where a fall is likely, which Wang's distortion weighs
# by beta).
# Environment: ITERATIONS (default 1775: 200 past the start), SEED (default the start's, 1),
# THREADS (1), DPPO (build/dppo).
set -euo pipefail
cd "$(dirname "$0")/.."
source experiments/lib.sh
action="${1:?usage: experiments/weak_robot.sh train|eval NAME}"
name="${2:?NAME: t45 | v12 | t45s | t45b | t45p | p80 | f80}"
weak=(--set locomotion.control.torque_limit=45)
start_from=1  # a new run with --start-from (else a resumed copy of the start)
case "$name" in
  t45) settings=("${weak[@]}") start_from=0 ;;
  v12) settings=(--set locomotion.control.velocity_limit=12) start_from=0 ;;
  t45s) settings=("${weak[@]}") ;;
  t45b) settings=("${weak[@]}" --set policy.critic_sees_beta=true) ;;
  t45p) settings=("${weak[@]}" --set ppo.terminal_premium=true) ;;
  p80) settings=(--set ppo.terminal_premium=true) ;;
  f80) settings=(--set ppo.terminal_premium=true --set locomotion.rewards.termination=-5) ;;
  *) echo "unknown NAME '$name' (t45 v12 t45s t45b t45p p80 f80)" >&2; exit 2 ;;
esac
# SEED: a second fine-tune from the same start with other episodes and minibatches
seed="${SEED:-1}"
run="runs/experiments/refusal_study/$name/seed$seed"
kept="results/refusal_study/$name/seed$seed"
start="results/locomotion_rough/wang_alive2"
start_iteration=1575  # of $start: the fine-tune's own rows and checkpoints come after it
dppo="${DPPO:-build/dppo}"
iterations="${ITERATIONS:-1775}"

# the run dir from results/ (a new machine), else (a run that resumes a copy) from the alive-x2
# policy it starts at
restore() {
  [ -f "$run/latest.pt" ] && return 0
  if [ -f "$kept/latest.pt" ]; then
    restore_run "$run" "$kept"
  elif [ "$start_from" = 0 ]; then
    restore_run "$run" "$start"
  fi
}

case "$action" in
  train)
    restore
    begin=(--resume)
    [ -f "$run/latest.pt" ] || begin=(--start-from "$start/latest.pt")
    $dppo train "${begin[@]}" --out "$run" "${settings[@]}" --set runner.iterations="$iterations" \
      --set runner.save_interval=50 --threads "${THREADS:-1}" --set "seed=$seed"
    keep_run "$run" "$kept" "$start_iteration"
    ;;
  eval)
    restore
    stepup_checkpoints "$dppo" "$run" "$kept" "$start_iteration"
    final_tables "$dppo" "$kept"
    ;;
  *) echo "usage: experiments/weak_robot.sh train|eval NAME" >&2; exit 2 ;;
esac
