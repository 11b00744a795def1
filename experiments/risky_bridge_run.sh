# Sourced by the risky_bridge experiment scripts: one run of a config on one seed, trained with
# one thread up to the config's iterations (continuing with --resume if it stopped short), its
# metrics trimmed to every 10th row and its checkpoint at those iterations evaluated over 2000
# episodes per beta, kept in results/risk_testbed/METHOD/seedN/ (metrics.jsonl, risk_table.json).
# Skipped when that table exists (possibly made on another machine).
#   risky_bridge_run METHOD CONFIG SEED RUN_DIR     (uses $dppo)
risky_bridge_run() {
  local method=$1 config=$2 seed=$3 dir=$4
  local kept="results/risk_testbed/$method/seed$seed"
  [ -f "$kept/risk_table.json" ] && return 0
  local iterations
  iterations=$($dppo config --config "$config" | python3 -c 'import sys, tomllib
print(tomllib.loads(sys.stdin.read())["runner"]["iterations"])')
  mkdir -p "$dir" "$kept"
  if [ ! -f "$dir/checkpoint_$iterations.pt" ]; then
    $dppo train --config "$config" --set seed="$seed" --threads 1 --out "$dir" \
      $([ -f "$dir/latest.pt" ] && echo --resume) > "$dir.log"
  fi
  awk 'NR % 10 == 0' "$dir/metrics.jsonl" > "$kept/metrics.jsonl"
  $dppo eval --checkpoint "$dir/checkpoint_$iterations.pt" --episodes 2000 --threads 1 \
    --out "$kept/risk_table.json.tmp" > /dev/null
  mv "$kept/risk_table.json.tmp" "$kept/risk_table.json"
}
