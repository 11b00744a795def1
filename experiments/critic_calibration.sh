#!/usr/bin/env bash
# What the critic predicts where the refusal is tested, against the returns then realised
# (evaluation only; the critic issue's part 1):
#   experiments/critic_calibration.sh NAME CHECKPOINT    results in results/critic_calibration/NAME/
#   step_up.json    10, 27 and 41 cm steps, 40 trials per cell at 1.2 m/s, beta -1.5 / 0 / +1.5;
#                   per cell "critic_probes": the critic read 1.0 m and 0.5 m before the edge, at
#                   the edge and when a foot first got on top ("engaged"), its calibration against
#                   the discounted returns realised from there (training's reward and gamma; a
#                   trial that ends upright bootstraps from the critic's last quantiles)
#   course.json     the obstacle course, the same betas and probes before each obstacle
#   calibrate_TYPE.json   `dppo calibrate` on training's own terrain: every tile of TYPE (pit,
#                   stairs_down), levels 0-9, 100 episodes per beta, in the evaluation world (no
#                   noise, pushes or randomisation; the command 1 m/s forward)
#   calibrate_TYPE_randomized.json   the same in training's world (locomotion.eval_randomize:
#                   its randomisation, noise and pushes)
#   *_sampled.json  the same with the actions drawn as in training (--stochastic): the policy
#                   the critic was trained to predict, where the others run its mean action
# Files already there are kept (delete one to redo it). THREADS (default 1), DPPO (build/dppo).
set -euo pipefail
cd "$(dirname "$0")/.."
name="${1:?usage: experiments/critic_calibration.sh NAME CHECKPOINT}"
checkpoint="${2:?usage: experiments/critic_calibration.sh NAME CHECKPOINT}"
dppo="${DPPO:-build/dppo}"
threads="${THREADS:-1}"
out="results/critic_calibration/$name"
mkdir -p "$out"
betas=--betas=-1.5,0,1.5

keep() {  # keep FILE COMMAND...: run COMMAND --out FILE.tmp unless FILE exists, then move it
  local file="$1"
  shift
  [ -f "$file" ] && { echo "kept: $file"; return 0; }
  "$@" --out "$file.tmp" > /dev/null
  mv "$file.tmp" "$file"
  echo "wrote $file"
}

for actions in mean sampled; do
  suffix="" flag=()
  [ $actions = sampled ] && suffix=_sampled flag=(--stochastic)
  keep "$out/step_up$suffix.json" $dppo stepup --checkpoint "$checkpoint" \
    --heights 0.10,0.27,0.41 "$betas" --trials 40 --speed 1.2 "${flag[@]}"
  keep "$out/course$suffix.json" $dppo course --checkpoint "$checkpoint" "$betas" --trials 40 \
    "${flag[@]}"
  for type in pit stairs_down; do
    keep "$out/calibrate_$type$suffix.json" $dppo calibrate --checkpoint "$checkpoint" "$betas" \
      --episodes 100 --threads "$threads" --set "locomotion.terrain.type=\"$type\"" "${flag[@]}"
  done
  keep "$out/calibrate_pit_randomized$suffix.json" $dppo calibrate --checkpoint "$checkpoint" \
    "$betas" --episodes 100 --threads "$threads" --set 'locomotion.terrain.type="pit"' \
    --set locomotion.eval_randomize=true "${flag[@]}"
done
echo "checkpoint: $checkpoint" > "$out/source.txt"
