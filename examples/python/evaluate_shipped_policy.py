#!/usr/bin/python3
"""The shipped rough-terrain policy evaluated from Python, as `dppo eval` does it: the policy's
own config in the deterministic evaluation setup, one robot per terrain tile (every level and
type), the first episode of each, the mean action, at three betas.
    PYTHONPATH=build/python examples/python/evaluate_shipped_policy.py [CHECKPOINT] [--episodes N]
Compare: build/dppo eval --checkpoint CHECKPOINT --episodes N --betas=-1.5,0,1.5 \\
             --set locomotion.eval_robots_per_tile=1"""
import argparse
import tempfile

import numpy as np
import torch

import dppo

parser = argparse.ArgumentParser()
parser.add_argument("checkpoint", nargs="?", default="results/locomotion_rough/wang/latest.pt")
parser.add_argument("--episodes", type=int, default=200)
parser.add_argument("--threads", type=int, default=2)
parser.add_argument("--seed", type=int, default=12345)  # dppo eval's default
args = parser.parse_args()
torch.set_num_threads(args.threads)

policy = dppo.load(args.checkpoint)
print(f"{args.checkpoint}: {policy.task}, {policy.algorithm} with {policy.metric.name}, "
      f"iteration {policy.iteration}; {policy.sign_convention}")
with tempfile.NamedTemporaryFile("w", suffix=".toml") as config:
    config.write(policy.config_toml)
    config.flush()
    for beta in (-1.5, 0.0, 1.5):
        env = dppo.make_env(policy.task, num_envs=args.episodes, config=config.name,
                            set={"locomotion.eval_robots_per_tile": 1}, threads=args.threads,
                            evaluation=True, beta=beta)
        env.set_trained_steps(policy.steps_per_env)
        obs, _ = env.reset(seed=args.seed)
        first = {}
        with torch.no_grad():
            while len(first) < args.episodes:
                obs, _, terminated, _, info = env.step(policy.act(torch.from_numpy(obs)).numpy())
                for i in np.flatnonzero(info.get("_episode", [])):
                    episode = info["episode"]  # a fall is an early termination
                    first.setdefault(i, (episode["original_return"][i], terminated[i],
                                         episode["lin_vel_error"][i]))
        returns, falls, errors = np.array(list(first.values())).T
        print(f"beta {beta:+.1f}: return {returns.mean():7.3f} (+- "
              f"{returns.std(ddof=1) / np.sqrt(len(returns)):.3f}), falls {falls.mean():.3f}, "
              f"velocity error {errors.mean():.3f}")
