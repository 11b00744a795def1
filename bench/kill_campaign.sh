#!/usr/bin/env bash
# Nothing lost after kill -9: N tiny risky_bridge trainings are killed at a random moment
# (KILL_MIN..KILL_MAX s in, default 1.5-6: mostly mid-training), resumed to a fixed length (or
# started again if killed before the first checkpoint), and checked: the resume succeeds, metrics.jsonl
# holds iterations 1..ITERATIONS in order exactly once, so do the TensorBoard event files (read
# by tests/support/read_tfevents.py, which checks every record's CRC), no temporary file is left, and
# latest.pt loads (sealed and intact).
#   bench/kill_campaign.sh [N=100] [WORK_DIR=/tmp/dppo_kill_campaign]   (DPPO=binary to override)
set -uo pipefail
cd "$(dirname "$0")/.."
runs="${1:-100}"
work="${2:-/tmp/dppo_kill_campaign}"
dppo="${DPPO:-build/dppo}"
iterations=40
tiny=(--task risky_bridge --threads 1 --set env.num_envs=16 --set runner.steps_per_env=8
      --set critic.num_quantiles=8 --set policy.actor_hidden=[16] --set policy.critic_hidden=[16])
rm -rf "$work"
mkdir -p "$work"
bad=0
mid_run=0
for ((k = 1; k <= runs; ++k)); do
  dir="$work/run$k"
  "$dppo" train "${tiny[@]}" --set runner.iterations=$iterations --out "$dir" > /dev/null 2>&1 &
  pid=$!
  sleep "$(awk -v s="$k" -v a="${KILL_MIN:-1.5}" -v b="${KILL_MAX:-6}" \
    'BEGIN { srand(s); printf "%.2f", a + (b - a) * rand() }')"
  kill -9 "$pid" 2> /dev/null
  wait "$pid" 2> /dev/null
  if [ -f "$dir/latest.pt" ]; then
    mid_run=$((mid_run + 1))
    "$dppo" train --resume --out "$dir" > "$dir.log" 2>&1 || { echo "run $k: resume failed"; bad=$((bad + 1)); continue; }
  else  # killed before the first checkpoint: start again
    rm -rf "$dir"
    "$dppo" train "${tiny[@]}" --set runner.iterations=$iterations --out "$dir" > "$dir.log" 2>&1
  fi
  got=$(python3 -c "import json,sys; print(' '.join(str(json.loads(l)['iteration']) for l in open(sys.argv[1])))" "$dir/metrics.jsonl")
  want=$(seq -s ' ' 1 $iterations)
  logged=$(/usr/bin/python3 tests/support/read_tfevents.py "$dir" 2>&1 | python3 -c "import json, sys
print(' '.join(str(e['step']) for e in map(json.loads, sys.stdin) if e['tag'] == 'Perf/total_fps'))" 2>&1)
  leftovers=$(find "$dir" -name '*.tmp*' | wc -l)
  if [ "$got" != "$want" ] || [ "$logged" != "$want" ] || [ "$leftovers" -ne 0 ]; then
    echo "run $k: inconsistent (iterations: $got; TensorBoard: $logged; temporary files: $leftovers)"
    bad=$((bad + 1))
  elif ! "$dppo" eval --checkpoint "$dir/latest.pt" --episodes 4 --threads 1 > /dev/null 2>&1; then
    echo "run $k: latest.pt does not load"
    bad=$((bad + 1))
  fi
done
echo "kill -9 campaign: $runs runs ($mid_run killed after their first checkpoint and resumed)," \
  "$((runs - bad)) consistent, $bad inconsistent"
[ "$bad" -eq 0 ]
