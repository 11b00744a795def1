#!/usr/bin/env bash
# The figures of README and results/: scripts/report.py over everything kept in results/
# (risky_bridge seeds, the rough quadruped run, calibration tables), into results/report/.
#   experiments/report.sh
set -euo pipefail
cd "$(dirname "$0")/.."
inputs=()
for path in results/risky_bridge_seeds results/locomotion_rough results/calibration; do
  [ -e "$path" ] && inputs+=("$path")
done
/usr/bin/python3 scripts/report.py "${inputs[@]}" --out results/report --title "dppo results"
