#!/usr/bin/env bash
# End-to-end training throughput on risky_bridge (env stepping, inference, GAE/SR(lambda) and the
# update), from the run's own metrics: env steps per second over iterations 11..N.
#   [DPPO=binary] bench/risky_bridge_e2e.sh [THREADS] [ITERATIONS]
set -euo pipefail
cd "$(dirname "$0")/.."
threads="${1:-2}"
iterations="${2:-60}"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"${DPPO:-build/dppo}" train --config configs/risky_bridge_wang.toml --threads "$threads" \
  --set runner.iterations="$iterations" --out "$dir/run" > /dev/null
python3 - "$dir/run/metrics.jsonl" "$threads" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])][10:]
total_steps = rows[-1]["total_steps"] - rows[0]["total_steps"]
seconds = rows[-1]["elapsed_s"] - rows[0]["elapsed_s"]
update = sum(r["update_s"] for r in rows[1:])
print("risky_bridge, %s threads: %.0f env steps/s end to end, update %.0f%% of the time"
      % (sys.argv[2], total_steps / seconds, 100 * update / seconds))
PY
