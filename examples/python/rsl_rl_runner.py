#!/usr/bin/python3
"""rsl_rl's own PPO runner on a dppo task through dppo.rsl_rl.VecEnv, then the trained policy
measured at three betas (optional: needs rsl_rl importable, e.g. PYTHONPATH=path/to/rsl_rl).

    PYTHONPATH=build/python:path/to/rsl_rl examples/python/rsl_rl_runner.py \
        [--task risky_bridge] [--iterations 100] [--envs 512] [--log-dir runs/rsl_rl]

rsl_rl 2.x's OnPolicyRunner (tensor observations; rsl_rl >= 3 needs --observations tensordict and
the tensordict package, and takes the same dict). The settings are dppo's PPO baseline on
risky_bridge (configs/risky_bridge_ppo.toml: 32 steps per env, 5 epochs x 4 minibatches, lambda
0.7, entropy 0.003, empirical normalisation). Without rsl_rl it says so and exits with 0.
"""
import argparse
import sys

import torch

from dppo.rsl_rl import VecEnv

try:
    from rsl_rl.runners import OnPolicyRunner
except ImportError as error:
    print(f"rsl_rl is not importable ({error}); this example is optional: put rsl_rl on "
          "PYTHONPATH to run it")
    sys.exit(0)


def train_cfg(args):
    return {
        "num_steps_per_env": 32, "save_interval": args.iterations, "empirical_normalization": True,
        "obs_groups": {"policy": ["policy"], "critic": ["policy"]},  # rsl_rl >= 3 reads it
        "policy": {"class_name": "ActorCritic", "init_noise_std": 1.0, "activation": "elu",
                   "actor_hidden_dims": [64, 64], "critic_hidden_dims": [64, 64]},
        "algorithm": {"class_name": "PPO", "value_loss_coef": 1.0, "use_clipped_value_loss": True,
                      "clip_param": 0.2, "entropy_coef": 0.003, "num_learning_epochs": 5,
                      "num_mini_batches": 4, "learning_rate": 1e-3, "schedule": "adaptive",
                      "gamma": 0.99, "lam": 0.7, "desired_kl": 0.01, "max_grad_norm": 1.0},
    }


def measure(policy, args, beta):
    """Mean of each episode metric over the first episode of every evaluation env at one beta."""
    env = VecEnv(args.task, args.envs, seed=12345, evaluation=True, beta=beta,
                 observations=args.observations)
    obs = env.get_observations()
    obs = obs[0] if isinstance(obs, tuple) else obs
    ended = torch.zeros(env.num_envs, dtype=torch.bool)
    sums = {}
    with torch.inference_mode():
        while not ended.all():
            obs, _, dones, extras = env.step(policy(obs))
            first = dones.bool() & ~ended
            if first.any():
                for name, values in env.episode_info.items():
                    sums[name] = sums.get(name, 0.0) + float(values[first.numpy()].sum())
                ended |= first
    return {name: total / env.num_envs for name, total in sums.items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="risky_bridge")
    parser.add_argument("--iterations", type=int, default=100)
    parser.add_argument("--envs", type=int, default=512)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--observations", default="tensor", choices=["tensor", "tensordict"])
    parser.add_argument("--log-dir", default="runs/rsl_rl",
                        help="TensorBoard files and models ('' for none: no tensorboard needed)")
    args = parser.parse_args()
    torch.manual_seed(args.seed)
    env = VecEnv(args.task, args.envs, threads=args.threads, seed=args.seed,
                 observations=args.observations)
    runner = OnPolicyRunner(env, train_cfg(args), args.log_dir or None, device="cpu")
    if not args.log_dir:
        runner.disable_logs = True  # rsl_rl 2.x stores its git state even without a log dir
    runner.learn(num_learning_iterations=args.iterations)
    policy = runner.get_inference_policy()
    for beta in (-1.5, 0.0, 1.5):
        row = measure(policy, args, beta)
        print(f"beta {beta:+.1f}: " + ", ".join(f"{k} {v:.3f}" for k, v in sorted(row.items())))


if __name__ == "__main__":
    main()
