#!/usr/bin/env bash
# Data-parallel training against one process on the same cores: end-to-end env steps per second
# of 2 ranks x 1 thread (`--nproc 2 --threads 1`) and 1 rank x 2 threads (`--threads 2`), the
# same envs per process, on risky_bridge and locomotion_rough, from the runs' own metrics (steps
# over the iterations after the first SKIP, so start-up and the first update are left out).
#   [DPPO=binary] bench/distributed_e2e.sh [BRIDGE_ITERATIONS] [ROUGH_ITERATIONS]
set -euo pipefail
cd "$(dirname "$0")/.."
dppo="${DPPO:-build/dppo}"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

rate() {  # env steps per second over the iterations after the first SKIP
  python3 - "$1" "$2" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])][int(sys.argv[2]):]
steps = rows[-1]["total_steps"] - rows[0]["total_steps"]
seconds = rows[-1]["elapsed_s"] - rows[0]["elapsed_s"]
update = sum(r["update_s"] for r in rows[1:])
print("%8.0f env steps/s  (update %2.0f%% of the time)" % (steps / seconds, 100 * update / seconds))
PY
}

one() {  # name config iterations skip args...
  local name="$1" config="$2" iterations="$3" skip="$4"
  shift 4
  "$dppo" train --config "$config" --set runner.iterations="$iterations" "$@" \
    --out "$dir/$name" > "$dir/$name.log" 2>&1
  printf "%-44s" "$name"
  rate "$dir/$name/metrics.jsonl" "$skip"
}

bridge="${1:-40}"
rough="${2:-6}"
one "risky_bridge, 1 rank x 2 threads" configs/risky_bridge_wang.toml "$bridge" 10 --threads 2
one "risky_bridge, 2 ranks x 1 thread" configs/risky_bridge_wang.toml "$bridge" 10 --threads 1 \
  --nproc 2
one "locomotion_rough, 1 rank x 2 threads" configs/locomotion_rough.toml "$rough" 2 --threads 2
one "locomotion_rough, 2 ranks x 1 thread" configs/locomotion_rough.toml "$rough" 2 --threads 1 \
  --nproc 2
# the same total envs (the same samples per iteration) as the one-process runs
one "risky_bridge, 2 ranks x 1 thread, 256 envs each" configs/risky_bridge_wang.toml "$bridge" 10 \
  --threads 1 --nproc 2 --set env.num_envs=256
one "locomotion_rough, 2 ranks x 1 thread, 512 envs each" configs/locomotion_rough.toml "$rough" 2 \
  --threads 1 --nproc 2 --set env.num_envs=512
