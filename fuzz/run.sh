#!/usr/bin/env bash
# Fuzzing under AddressSanitizer and UndefinedBehaviorSanitizer with libFuzzer (Debian's clang 14):
# builds the targets of fuzz/ into WORK_DIR, seeds each with real files (a runtime policy from
# `dppo export`, a sealed checkpoint from `dppo train`, every config in configs/) and runs RUNS
# inputs per target. Exits non-zero on any crash or sanitizer finding (the input is kept in
# WORK_DIR). TARGETS (default "runtime_policy sealed_file config") runs some of them.
#   fuzz/run.sh DPPO_BINARY WORK_DIR [RUNS=1000000]
set -euo pipefail
cd "$(dirname "$0")/.."
dppo="$1"
work="$2"
runs="${3:-1000000}"
cxx="${CXX_FUZZ:-clang++-14}"
command -v "$cxx" > /dev/null || { echo "fuzz: $cxx not found (scripts/install-deps.sh)"; exit 1; }
rm -rf "$work"
targets="${TARGETS:-runtime_policy sealed_file config}"
mkdir -p "$work/seeds_runtime_policy" "$work/seeds_sealed_file" "$work/seeds_config"
flags=(-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -Isrc)
"$cxx" "${flags[@]}" fuzz/runtime_policy_fuzz.cc -o "$work/runtime_policy_fuzz"
"$cxx" "${flags[@]}" fuzz/sealed_file_fuzz.cc src/dppo/util/files.cc -o "$work/sealed_file_fuzz"
# the config system without MuJoCo or LibTorch; toml++ compiled in (instrumented) and, as in the
# release library Debian ships, with NDEBUG (its debug asserts fire on input it then rejects)
"$cxx" "${flags[@]}" -DTOML_HEADER_ONLY=1 -DNDEBUG fuzz/config_fuzz.cc \
  src/dppo/config/{config_file,core_fields,task_sections,toml_guard}.cc \
  src/dppo/tasks/*/*_config.cc src/dppo/tasks/locomotion/terrain.cc \
  src/dppo/risk/distortion.cc src/dppo/util/files.cc -o "$work/config_fuzz"

# seeds: real files of a one-iteration run
"$dppo" train --task risky_bridge --threads 1 --set env.num_envs=8 --set runner.steps_per_env=4 \
  --set critic.num_quantiles=4 --set policy.actor_hidden=[8] --set policy.critic_hidden=[8] \
  --set runner.iterations=1 --out "$work/run" > /dev/null
"$dppo" export --checkpoint "$work/run/latest.pt" --format runtime \
  --out "$work/seeds_runtime_policy/policy.bin" > /dev/null
cp "$work/run/latest.pt" "$work/seeds_sealed_file/latest.pt"
find configs -name '*.toml' | while read -r f; do cp "$f" "$work/seeds_config/${f//\//_}"; done
# a key of 30,000 dotted parts (it crashed toml++'s parser before the guard refused it)
python3 -c 'print("a" + ".a" * 30000 + " = 1")' > "$work/seeds_config/deep_key.toml"

for target in $targets; do
  start=$(date +%s.%N)
  (cd "$work" && ./"${target}_fuzz" -runs="$runs" -max_len=65536 -print_final_stats=1 \
     "seeds_${target}" > "$target.log" 2>&1) || {
    echo "fuzz: $target FAILED (see $work/$target.log)"; tail -30 "$work/$target.log"; exit 1; }
  seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  executed=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/$target.log" | grep -o '[0-9]*$')
  echo "fuzz: $target: $executed inputs in $seconds s under ASan+UBSan, no finding"
done
