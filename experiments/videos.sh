#!/usr/bin/env bash
# Videos of a trained rough-terrain policy (no display needed): a seeking (beta -1.5, red) and an
# averse (beta +1.5, magenta) robot side by side at the 27 and 41 cm steps and on the obstacle
# course, and one robot on the course under an operator who switches beta.
#   experiments/videos.sh [RUN_DIR] [OUT_DIR]    (defaults runs/rough, runs/videos)
set -euo pipefail
cd "$(dirname "$0")/.."
run="${1:-runs/rough}"
out="${2:-runs/videos}"
mkdir -p "$out"
pair=(--run "$run" --betas=-1.5,1.5)
for height in 0.27 0.41; do
  build/dppo record "${pair[@]}" --scene "step:$height" \
    --timeline configs/timelines/step_up.toml --out "$out/step_${height}.mp4"
done
build/dppo record "${pair[@]}" --scene course --timeline configs/timelines/course.toml \
  --out "$out/course.mp4"
build/dppo record --run "$run" --scene course --timeline configs/timelines/operator.toml \
  --out "$out/operator.mp4"
