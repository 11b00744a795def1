#!/usr/bin/python3
"""step() from Python against the same envs stepped in C++, in one run:
    PYTHONPATH=build/python bench/python_env_bench.py [--envs 4096] [--steps 25] [--threads 2]
The C++ figure is build/bench/physics_bench's env policy steps/s for the reference settings (the
same task, batch, random actions N(0, 0.5) and timing of step() alone)."""
import argparse
import re
import subprocess
import time

import numpy as np

import dppo

parser = argparse.ArgumentParser()
parser.add_argument("--envs", type=int, default=4096)
parser.add_argument("--steps", type=int, default=25)
parser.add_argument("--threads", type=int, default=2)
parser.add_argument("--bench", default="build/bench/physics_bench")
args = parser.parse_args()

env = dppo.make_env("locomotion_rough", num_envs=args.envs, threads=args.threads)
env.reset(seed=1)
rng = np.random.default_rng(2)
elapsed = 0.0
for _ in range(args.steps):
    actions = rng.normal(0, 0.5, env.action_space.shape).astype(np.float32)
    start = time.perf_counter()
    env.step(actions)
    elapsed += time.perf_counter() - start
python_rate = args.envs * args.steps / elapsed
del env

out = subprocess.run([args.bench, "--envs", str(args.envs), "--steps", str(args.steps),
                      "--threads", str(args.threads), "--only", "reference"],
                     capture_output=True, text=True, check=True).stdout
cpp_rate = float(re.search(r"^reference\s+(\d+)", out, re.M).group(1))
print(f"locomotion_rough, {args.envs} envs, {args.threads} threads, {args.steps} steps: "
      f"Python {python_rate:.0f}, C++ {cpp_rate:.0f} policy steps/s "
      f"(Python / C++ = {python_rate / cpp_rate:.3f})")
