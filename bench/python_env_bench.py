#!/usr/bin/python3
"""step() from Python, plain and through dppo.rsl_rl's VecEnv, against the same envs stepped in
C++, in one run:
    PYTHONPATH=build/python bench/python_env_bench.py [--envs 4096] [--steps 25] [--threads 2]
The C++ figure is build/bench/physics_bench's env policy steps/s for the reference settings (the
same task, batch, random actions N(0, 0.5) and timing of step() alone). The adapter is handed
torch tensors, as rsl_rl's runner hands them."""
import argparse
import re
import subprocess
import time

import numpy as np
import torch

import dppo
from dppo.rsl_rl import VecEnv

parser = argparse.ArgumentParser()
parser.add_argument("--envs", type=int, default=4096)
parser.add_argument("--steps", type=int, default=25)
parser.add_argument("--threads", type=int, default=2)
parser.add_argument("--bench", default="build/bench/physics_bench")
args = parser.parse_args()


def policy_steps_per_second(step, to_input):
    rng = np.random.default_rng(2)
    elapsed = 0.0
    for _ in range(args.steps):
        actions = to_input(rng.normal(0, 0.5, (args.envs, 12)).astype(np.float32))
        start = time.perf_counter()
        step(actions)
        elapsed += time.perf_counter() - start
    return args.envs * args.steps / elapsed


env = dppo.make_env("locomotion_rough", num_envs=args.envs, threads=args.threads)
env.reset(seed=1)
python_rate = policy_steps_per_second(env.step, lambda a: a)
del env
adapter = VecEnv("locomotion_rough", num_envs=args.envs, threads=args.threads, seed=1)
adapter_rate = policy_steps_per_second(adapter.step, torch.from_numpy)
del adapter

out = subprocess.run([args.bench, "--envs", str(args.envs), "--steps", str(args.steps),
                      "--threads", str(args.threads), "--only", "reference"],
                     capture_output=True, text=True, check=True).stdout
cpp_rate = float(re.search(r"^reference\s+(\d+)", out, re.M).group(1))
print(f"locomotion_rough, {args.envs} envs, {args.threads} threads, {args.steps} steps: "
      f"Python {python_rate:.0f}, rsl_rl adapter {adapter_rate:.0f}, C++ {cpp_rate:.0f} policy "
      f"steps/s (Python / C++ = {python_rate / cpp_rate:.3f}, adapter / Python = "
      f"{adapter_rate / python_rate:.3f})")
