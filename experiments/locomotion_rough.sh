#!/usr/bin/env bash
# Rough-terrain runs of the paper's methods (locomotion_rough.toml plus configs/methods/METHOD.toml),
# trained across sessions and machines:
#   experiments/locomotion_rough.sh train [METHOD] [RUN_DIR]  train (or continue) until done or
#                                                             interrupted
#   experiments/locomotion_rough.sh save  [METHOD] [RUN_DIR]  keep the run in results/ (latest
#                                                             checkpoint, config, every 10th
#                                                             metrics row)
#   experiments/locomotion_rough.sh eval  [METHOD] [RUN_DIR]  risk sweep (one robot per tile, 200),
#                                                             step-up height sweep (10-50 cm, 40
#                                                             trials, 1.2 m/s), obstacle course
#                                                             (40 trials) and calibration
# METHOD: wang (default) | wang_alive2 | wang_qh | wang_srl | wang_1step | cvar | dppo | ppo | ppo1
# | ppo2 | sac | dsac (the table of docs/variants.md). Results go to results/locomotion_rough/METHOD/; a run
# directory that is gone (a new machine) is restored from there first, so `train` always
# continues the latest saved state. RUN_DIR defaults to runs/experiments/rough_METHOD.
set -euo pipefail
cd "$(dirname "$0")/.."
source experiments/lib.sh
action="${1:-train}"
method="${2:-wang}"
run="${3:-runs/experiments/rough_$method}"
kept="results/locomotion_rough/$method"
dppo="${DPPO:-build/dppo}"

# the method's config (lib.sh's method_config): dppo_METHOD for the DPPO variants, else METHOD
case "$method" in
  wang | wang_alive2 | wang_qh | wang_srl | wang_1step | cvar)
    config=$(method_config rough "dppo_$method") ;;
  dppo | ppo | ppo1 | ppo2 | sac | dsac) config=$(method_config rough "$method") ;;
  *) echo "unknown method '$method' (wang wang_alive2 wang_qh wang_srl wang_1step cvar dppo ppo ppo1 ppo2" \
          "sac dsac)" >&2
     exit 2 ;;
esac

case "$action" in
  train)
    restore_run "$run" "$kept"
    if [ -f "$run/latest.pt" ]; then
      $dppo train --resume --out "$run"
    else
      # shellcheck disable=SC2086  # config is --config FILE [--config FILE]
      $dppo train $config --out "$run"
    fi
    ;;
  save)
    keep_run "$run" "$kept"
    du -h "$kept/latest.pt"
    ;;
  eval)
    restore_run "$run" "$kept"
    $dppo eval --checkpoint "$run/latest.pt" --episodes 200 \
      --set locomotion.eval_robots_per_tile=1 --out "$kept/risk_table.json"
    $dppo stepup --checkpoint "$run/latest.pt" --trials 40 --speed 1.2 \
      --heights 0.10,0.15,0.20,0.25,0.27,0.30,0.35,0.40,0.41,0.45,0.50 --out "$kept/step_up.json"
    $dppo course --checkpoint "$run/latest.pt" --trials 40 --out "$kept/course.json"
    if [ "${method#ppo}" = "$method" ] && [ "$method" != sac ]; then  # no value distribution
      $dppo calibrate --checkpoint "$run/latest.pt" --episodes 100 --snapshot-steps 0,100,300 \
        --out "$kept/calibration.json"
    fi
    ;;
  *)
    echo "usage: experiments/locomotion_rough.sh train|save|eval [METHOD] [RUN_DIR]" >&2
    exit 2
    ;;
esac
