#!/usr/bin/env bash
# Risk-aware navigation on the obstacle course (docs/experiments/navigation.md): both course
# routes (configs/routes/course_*.toml), the planners fixed at -1.5 / 0 / +1.5, segments and
# critic, TRIALS trials each, kept in results/navigation/NAME.json:
#   experiments/navigation.sh [NAME [CHECKPOINT]]    default: shipped, the shipped policy
#                                                    (results/locomotion_rough/wang/latest.pt)
# then a replication on the long way with other starts (seed 3, 2 x TRIALS trials, the best fixed
# beta and the critic planner): NAME_around_seed3.json.
# A table already there is kept (delete it to redo); an interrupted one leaves NAME.json.partial.
# Environment: TRIALS (40), THREADS (2), CRITIC (the critic planner's spec, default "critic"),
# SEED (of the starts, default 2: the critic planner's threshold was read off seed 1's), DPPO
# (build/dppo).
set -euo pipefail
cd "$(dirname "$0")/.."
name="${1:-shipped}"
checkpoint="${2:-results/locomotion_rough/wang/latest.pt}"
trials="${TRIALS:-40}"
dppo="${DPPO:-build/dppo}"
mkdir -p results/navigation
out="results/navigation/$name.json"
if [ -f "$out" ]; then
  echo "kept: $out"
else
  "$dppo" navigate --checkpoint "$checkpoint" \
    --route configs/routes/course_shortest.toml --route configs/routes/course_around.toml \
    --planner fixed:-1.5 --planner fixed:0 --planner fixed:1.5 --planner segments \
    --planner "${CRITIC:-critic}" --trials "$trials" --threads "${THREADS:-2}" --seed "${SEED:-2}" \
    --out "$out"
fi
again="results/navigation/${name}_around_seed3.json"
if [ -f "$again" ]; then
  echo "kept: $again"
else
  "$dppo" navigate --checkpoint "$checkpoint" --route configs/routes/course_around.toml \
    --planner fixed:1.5 --planner "${CRITIC:-critic}" --trials $((2 * trials)) \
    --threads "${THREADS:-2}" --seed 3 --out "$again"
fi
