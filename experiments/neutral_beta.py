"""The risk-neutral beta of a run's config.toml: 1 for CVaR, 0 for the other metrics (and for
the reward-shaping baselines PPO1, 1 = the original reward).
    python3 experiments/neutral_beta.py RUN/config.toml"""
import sys
import tomllib

config = tomllib.load(open(sys.argv[1], "rb"))
metric = config.get("risk", {}).get("metric", "wang")
shaping = config.get("locomotion", {}).get("rewards", {}).get("shaping", "none")
print(1 if metric == "cvar" or shaping == "ppo1" else 0)
