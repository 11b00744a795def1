#!/usr/bin/env bash
# The figures kept in results/report/ are what experiments/report.sh draws from the kept results,
# byte for byte: a figure changes in git only when the data behind it did.
#   tests/check_report_figures.sh SOURCE_DIR WORK_DIR     (WORK_DIR is replaced)
set -euo pipefail
source_dir="$(cd "$1" && pwd)"
work="$2"
rm -rf "$work"
REPORT_DIR="$work" "$source_dir/experiments/report.sh" > /dev/null
status=0
cd "$source_dir/results/report"
while IFS= read -r png; do
  cmp -s "$png" "$work/$png" || { echo "differs from what report.sh draws: results/report/${png#./}"; status=1; }
done < <(find . -name '*.png' | sort)
cd "$work"
while IFS= read -r png; do
  [ -f "$source_dir/results/report/$png" ] || { echo "drawn but not kept: results/report/${png#./}"; status=1; }
done < <(find . -name '*.png' | sort)
[ "$status" = 0 ] && echo "every kept figure is reproduced byte for byte"
exit "$status"
