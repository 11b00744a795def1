#!/usr/bin/python3
"""PPO in plain PyTorch on dppo's envs: the risky_bridge testbed, with configs/risky_bridge_ppo.toml's
settings (512 envs x 32 steps, 400 iterations, 5 epochs x 4 minibatches, adaptive learning rate,
GAE lambda 0.7, entropy 0.003), then the deterministic evaluation `dppo eval` runs (the first
episode of each of 2000 envs at beta 0).
    PYTHONPATH=build/python examples/python/ppo_risky_bridge.py [--seed 1] [--iterations 400]
"""
import argparse

import numpy as np
import torch
from torch import nn

import dppo

parser = argparse.ArgumentParser()
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--iterations", type=int, default=400)
parser.add_argument("--envs", type=int, default=512)
parser.add_argument("--steps", type=int, default=32)
parser.add_argument("--episodes", type=int, default=2000)
args = parser.parse_args()
torch.manual_seed(args.seed)
torch.set_num_threads(1)
gamma, lam, clip, entropy_coef, desired_kl = 0.99, 0.7, 0.2, 0.003, 0.01


def mlp(inputs, outputs):
    return nn.Sequential(nn.Linear(inputs, 64), nn.ELU(), nn.Linear(64, 64), nn.ELU(),
                         nn.Linear(64, outputs))


class Normalizer:  # running mean and variance of the observations, as rsl_rl's
    def __init__(self, n):
        self.mean, self.var, self.count = torch.zeros(n), torch.ones(n), 1e-4

    def update(self, x):
        batch_mean, batch_var, n = x.mean(0), x.var(0, unbiased=False), x.shape[0]
        delta, total = batch_mean - self.mean, self.count + n
        self.mean = self.mean + delta * n / total
        self.var = (self.var * self.count + batch_var * n + delta ** 2 * self.count * n / total) / total
        self.count = total

    def __call__(self, x):
        return (x - self.mean) / (self.var.sqrt() + 1e-8)


env = dppo.make_env("risky_bridge", num_envs=args.envs, config="configs/risky_bridge_ppo.toml")
num_obs, num_actions = env.single_observation_space.shape[0], env.single_action_space.shape[0]
actor, critic = mlp(num_obs, num_actions), mlp(num_obs, 1)
log_std = nn.Parameter(torch.zeros(num_actions))
params = list(actor.parameters()) + list(critic.parameters()) + [log_std]
optimiser = torch.optim.Adam(params, lr=1e-3)
norm = Normalizer(num_obs)
obs, _ = env.reset(seed=args.seed)
obs = torch.from_numpy(obs)

for iteration in range(args.iterations):
    rollout = {k: [] for k in ("obs", "actions", "logp", "values", "rewards", "dones", "means")}
    old_log_std = log_std.detach().clone()
    with torch.no_grad():
        for _ in range(args.steps):
            norm.update(obs)
            x = norm(obs)
            mean = actor(x)
            dist = torch.distributions.Normal(mean, log_std.exp())
            action = dist.sample()
            next_obs, reward, terminated, truncated, info = env.step(action.numpy())
            reward = torch.from_numpy(reward)
            if truncated.any():  # a timeout bootstraps the value of its final observation
                final = torch.from_numpy(info["final_obs"][truncated])
                reward[truncated] += gamma * critic(norm(final)).squeeze(1)
            for k, v in zip(rollout, (x, action, dist.log_prob(action).sum(1),
                                      critic(x).squeeze(1), reward,
                                      torch.from_numpy(terminated | truncated).float(), mean)):
                rollout[k].append(v)
            obs = torch.from_numpy(next_obs)
        last_value = critic(norm(obs)).squeeze(1)
    r = {k: torch.stack(v) for k, v in rollout.items()}  # [T, E]
    next_values = torch.cat([r["values"][1:], last_value.unsqueeze(0)])
    advantages = dppo.generalized_advantages(r["rewards"], r["values"], next_values, r["dones"],
                                             r["dones"], gamma, lam)
    returns = advantages + r["values"]
    advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8)
    flat = {k: v.flatten(0, 1) for k, v in r.items()}
    flat["advantages"], flat["returns"] = advantages.flatten(), returns.flatten()
    samples = flat["obs"].shape[0]
    for _ in range(5):
        for batch in torch.randperm(samples).chunk(4):
            mean = actor(flat["obs"][batch])
            dist = torch.distributions.Normal(mean, log_std.exp())
            logp = dist.log_prob(flat["actions"][batch]).sum(1)
            ratio = (logp - flat["logp"][batch]).exp()
            adv = flat["advantages"][batch]
            surrogate = -torch.min(ratio * adv, ratio.clamp(1 - clip, 1 + clip) * adv).mean()
            value = critic(flat["obs"][batch]).squeeze(1)
            old_value, target = flat["values"][batch], flat["returns"][batch]
            clipped = old_value + (value - old_value).clamp(-clip, clip)
            value_loss = torch.max((value - target) ** 2, (clipped - target) ** 2).mean()
            loss = surrogate + value_loss - entropy_coef * dist.entropy().sum(1).mean()
            optimiser.zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(params, 1.0)
            optimiser.step()
            with torch.no_grad():  # adaptive learning rate on the KL to the rollout's policy
                kl = (log_std - old_log_std + (old_log_std.exp() ** 2 + (
                    flat["means"][batch] - mean) ** 2) / (2 * log_std.exp() ** 2) - 0.5)
                kl = kl.sum(1).mean().item()
            lr = optimiser.param_groups[0]["lr"]
            if kl > 2 * desired_kl:
                lr = max(1e-5, lr / 1.5)
            elif kl < desired_kl / 2:
                lr = min(1e-2, lr * 1.5)
            for group in optimiser.param_groups:
                group["lr"] = lr
    if (iteration + 1) % 50 == 0:
        print(f"iteration {iteration + 1}: mean reward per step {r['rewards'].mean():.4f}")

# the deterministic evaluation: the first episode of each env, beta 0
evaluation = dppo.make_env("risky_bridge", num_envs=args.episodes,
                           config="configs/risky_bridge_ppo.toml", evaluation=True, beta=0.0)
obs, _ = evaluation.reset(seed=1)
first = {}
with torch.no_grad():
    while len(first) < args.episodes:
        actions = actor(norm(torch.from_numpy(obs))).numpy()
        obs, _, _, _, info = evaluation.step(actions)
        for i in np.flatnonzero(info.get("_episode", [])):
            first.setdefault(i, (info["episode"]["r"][i], info["episode"]["fell"][i]))
returns, falls = np.array(list(first.values())).T
print(f"evaluation, beta 0, {args.episodes} episodes: mean return {returns.mean():.3f} "
      f"(+- {returns.std(ddof=1) / np.sqrt(args.episodes):.3f}), fall rate {falls.mean():.3f}")
