#!/usr/bin/env bash
# IQN's CPW and Pow distortions (added by CONTRIBUTING.md's risk-metric recipe) on the
# risky_bridge testbed, seed 1 each, as the CVaR baseline is run (experiments/risky_bridge.sh):
# tables and every 10th metrics row in results/risk_testbed/{cpw,pow}/seed1/. Resumable; a run
# whose table is kept is skipped.
#   experiments/iqn_metrics.sh [RUN_DIR]      (default runs/risk_testbed)
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-runs/risk_testbed}"
dppo="${DPPO:-build/dppo}"
source experiments/risky_bridge_run.sh

for method in cpw pow; do
  risky_bridge_run "$method" "configs/risky_bridge_$method.toml" 1 "$runs/$method/seed1"
done
