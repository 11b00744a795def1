#!/usr/bin/env bash
# Rough-terrain DPPO-Wang (configs/locomotion_rough.toml), trained across sessions and machines:
#   experiments/locomotion_rough.sh train [RUN_DIR]   train (or continue) until interrupted or done
#   experiments/locomotion_rough.sh save  [RUN_DIR]   keep the run in results/ (latest checkpoint,
#                                                     config, every 10th metrics row)
#   experiments/locomotion_rough.sh eval  [RUN_DIR]   risk sweep (one robot per tile, 200), the
#                                                     step-up height sweep (10-50 cm, 40 trials)
#                                                     and the critic's calibration, into results/
# A run directory that is gone (a new machine) is restored from results/ before training, so
# `train` always continues the latest saved state. RUN_DIR defaults to runs/experiments/rough.
set -euo pipefail
cd "$(dirname "$0")/.."
action="${1:-train}"
run="${2:-runs/experiments/rough}"
kept=results/locomotion_rough
dppo="${DPPO:-build/dppo}"

restore() {
  [ -f "$run/latest.pt" ] && return 0
  [ -f "$kept/latest.pt" ] || return 0
  mkdir -p "$run"
  cp "$kept/latest.pt" "$kept/config.toml" "$run/"
  # the metrics rows up to the checkpoint (every 10th was kept)
  cp "$kept/metrics.jsonl" "$run/metrics.jsonl"
  echo "restored $run from $kept"
}

case "$action" in
  train)
    restore
    if [ -f "$run/latest.pt" ]; then
      $dppo train --resume --out "$run"
    else
      $dppo train --config configs/locomotion_rough.toml --out "$run"
    fi
    ;;
  save)
    mkdir -p "$kept"
    cp "$run/latest.pt" "$kept/latest.pt.tmp" && mv "$kept/latest.pt.tmp" "$kept/latest.pt"
    cp "$run/config.toml" "$kept/config.toml"
    awk 'NR % 10 == 0' "$run/metrics.jsonl" > "$kept/metrics.jsonl"
    du -h "$kept/latest.pt"
    ;;
  eval)
    restore
    $dppo eval --checkpoint "$run/latest.pt" --episodes 200 \
      --set locomotion.eval_robots_per_tile=1 --out "$kept/risk_table.json"
    $dppo stepup --checkpoint "$run/latest.pt" --betas=-1.5,0,1.5 --trials 40 --speed 1.2 \
      --heights 0.10,0.15,0.20,0.25,0.27,0.30,0.35,0.40,0.41,0.45,0.50 --out "$kept/step_up.json"
    $dppo calibrate --checkpoint "$run/latest.pt" --betas=-1.5,0,1.5 --episodes 100 \
      --snapshot-steps 0,100,300 --out "$kept/calibration.json"
    ;;
  *)
    echo "usage: experiments/locomotion_rough.sh train|save|eval [RUN_DIR]" >&2
    exit 2
    ;;
esac
