#!/usr/bin/env bash
# End-to-end training speed (collection + update) of DPPO-Wang on rough terrain under two physics
# settings, alternated ROUNDS times on the same machine: the model file's
# (configs/locomotion_rough.toml with configs/physics/model_file.toml) and a candidate
# (configs/CANDIDATE.toml, by default the recipe's own: dppo's collider, Newton 5); env steps per
# second over iterations 2..ITERATIONS of fresh runs, from their own metrics (start-up and the
# first update left out), and the update's share of the time.
#   [DPPO=binary] bench/physics_e2e.sh [ITERATIONS=5] [ROUNDS=2] [THREADS=2] [CANDIDATE]
set -euo pipefail
cd "$(dirname "$0")/.."
dppo="${DPPO:-build/dppo}"
iterations="${1:-5}" rounds="${2:-2}" threads="${3:-2}" candidate="${4:-locomotion_rough}"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
for round in $(seq "$rounds"); do
  for config in model_file "$candidate"; do
    out="$dir/$(basename "$config").$round"
    configs=(--config "configs/$config.toml")
    if [ "$config" = model_file ]; then
      configs=(--config configs/locomotion_rough.toml --config configs/physics/model_file.toml)
    fi
    "$dppo" train "${configs[@]}" --set runner.iterations="$iterations" \
      --threads "$threads" --out "$out" > "$out.log" 2>&1
    python3 - "$out/metrics.jsonl" "$config" "$round" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])][1:]
steps = rows[-1]["total_steps"] - rows[0]["total_steps"]
seconds = rows[-1]["elapsed_s"] - rows[0]["elapsed_s"]
update = sum(r["update_s"] for r in rows[1:])
print("%-22s round %s: %6.0f env steps/s (update %2.0f%% of the time)"
      % (sys.argv[2], sys.argv[3], steps / seconds, 100 * update / seconds))
PY
  done
done
