# What the campaign scripts share (source it): a run directory under runs/ is kept in results/
# (its latest checkpoint, config and every 10th metrics row) after every run, and restored from
# there on a machine where runs/ is gone, so that every run continues where the last session
# stopped. docs/design.md "What results/ keeps".

# keep_run RUN KEPT [AFTER]: RUN's latest.pt (replaced atomically), config.toml and trimmed
# metrics into KEPT; with AFTER only the rows past that iteration (a fine-tune's own)
keep_run() {
  local run="$1" kept="$2" after="${3:-}"
  mkdir -p "$kept"
  # an unchanged checkpoint keeps its time, so that the tables measured on it stay fresh (stale)
  cmp -s "$run/latest.pt" "$kept/latest.pt" ||
    { cp "$run/latest.pt" "$kept/latest.pt.tmp" && mv "$kept/latest.pt.tmp" "$kept/latest.pt"; }
  cp "$run/config.toml" "$kept/config.toml"
  python3 experiments/trim_metrics.py "$run/metrics.jsonl" ${after:+--after "$after"} \
    > "$kept/metrics.jsonl.tmp" && mv "$kept/metrics.jsonl.tmp" "$kept/metrics.jsonl"
}

# restore_run RUN KEPT: a RUN without latest.pt continues from KEPT's, if KEPT has one
restore_run() {
  local run="$1" kept="$2"
  [ -f "$run/latest.pt" ] || [ ! -f "$kept/latest.pt" ] && return 0
  mkdir -p "$run"
  cp "$kept/latest.pt" "$kept/config.toml" "$kept/metrics.jsonl" "$run/"
  echo "restored $run from $kept"
}

# method_config TERRAIN METHOD: the --config arguments of METHOD on TERRAIN (flat | rough): the
# terrain's file then the method's (configs/locomotion_TERRAIN.toml, configs/methods/METHOD.toml),
# or configs/TERRAIN/METHOD.toml where the terrain has its own variant (a physics setting, N pinned
# to 100 for the runs kept from before N became 200). The experiments' methods train on the robot
# of every run they compare with, the ANYmal-C-like model with PD motors (configs/robots/), and on
# rough terrain under the model file's physics (configs/physics/). With ROBOT=anymal_c they train
# the recipe as it is: ANYbotics' URDF with legged_gym's actuator network, the recipe's physics.
method_config() {
  if [ "${ROBOT:-anymal_c_like}" = anymal_c ]; then
    [ -f "configs/methods/$2.toml" ] || {
      echo "no config for '$2' (configs/methods/$2.toml)" >&2
      return 1
    }
    echo "--config configs/locomotion_$1.toml --config configs/methods/$2.toml"
  elif [ -f "configs/$1/$2.toml" ]; then
    echo "--config configs/$1/$2.toml"
  elif [ "$1" = rough ] && [ -f "configs/physics/$2.toml" ]; then
    echo "--config configs/physics/$2.toml"  # a physics candidate: the method with other physics
  elif [ -f "configs/methods/$2.toml" ]; then
    local physics=""
    [ "$1" = rough ] && physics=" --config configs/physics/model_file.toml"
    echo "--config configs/locomotion_$1.toml --config configs/robots/anymal_c_like.toml$physics" \
      "--config configs/methods/$2.toml"
  else
    echo "no config for '$2' on $1 terrain (configs/methods/$2.toml, configs/$1/$2.toml," \
      "configs/physics/$2.toml)" >&2
    return 1
  fi
}

# last_iteration METRICS: the last iteration in a metrics.jsonl (0 if none)
last_iteration() {
  python3 -c 'import json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
print(int(rows[-1]["iteration"]) if rows else 0)' "$1" 2>/dev/null || echo 0
}

# stale OUT INPUT: OUT is missing or older than INPUT (an evaluation to redo)
stale() { [ ! "$1" -nt "$2" ]; }

# The step-up protocol of the refusal study: 1.2 m/s, betas -1.5 / 0 / +1.5, 40 trials per cell,
# on THREADS threads (default 1; the tables do not depend on it).
# stepup_checkpoints DPPO RUN KEPT AFTER [EVERY]: 27 and 41 cm at every checkpoint_N.pt of RUN
# past iteration AFTER (with EVERY, those whose N is a multiple of it) not yet measured
# (KEPT/checkpoints/step_up_N.json)
stepup_checkpoints() {
  local dppo="$1" run="$2" kept="$3" after="$4" every="${5:-1}" checkpoint it out
  mkdir -p "$kept/checkpoints"
  for checkpoint in "$run"/checkpoint_*.pt; do
    [ -e "$checkpoint" ] || continue
    it=$(basename "$checkpoint" .pt); it=${it#checkpoint_}
    out="$kept/checkpoints/step_up_$it.json"
    [ "$it" -le "$after" ] || [ $((it % every)) -ne 0 ] || [ -f "$out" ] && continue
    $dppo stepup --checkpoint "$checkpoint" --heights 0.27,0.41 --betas=-1.5,0,1.5 --trials 40 \
      --speed 1.2 --threads "${THREADS:-1}" --out "$out.tmp" > /dev/null && mv "$out.tmp" "$out"
  done
}

# final_tables DPPO KEPT: the 10-50 cm height sweep and the obstacle course of KEPT/latest.pt
# (step_up.json, course.json), unless newer than the checkpoint
final_tables() {
  local dppo="$1" kept="$2"
  if stale "$kept/step_up.json" "$kept/latest.pt"; then
    $dppo stepup --checkpoint "$kept/latest.pt" --trials 40 --speed 1.2 --betas=-1.5,0,1.5 \
      --heights 0.10,0.15,0.20,0.25,0.27,0.30,0.35,0.40,0.41,0.45,0.50 --threads "${THREADS:-1}" \
      --out "$kept/step_up.json.tmp" > /dev/null && mv "$kept/step_up.json.tmp" "$kept/step_up.json"
  fi
  if stale "$kept/course.json" "$kept/latest.pt"; then
    $dppo course --checkpoint "$kept/latest.pt" --trials 40 --betas=-1.5,0,1.5 \
      --threads "${THREADS:-1}" --out "$kept/course.json.tmp" > /dev/null &&
      mv "$kept/course.json.tmp" "$kept/course.json"
  fi
}
