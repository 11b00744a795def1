"""Shared fixtures: the real `dppo` program (DPPO_BINARY, set by ctest) and a small DPPO-Wang
policy it trains on risky_bridge in seconds."""
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BINARY = os.environ.get("DPPO_BINARY", str(ROOT / "build" / "dppo"))
TINY = ["--threads", "1", "--set", "env.num_envs=32", "--set", "runner.steps_per_env=16",
        "--set", "critic.num_quantiles=16", "--set", "policy.actor_hidden=[16]",
        "--set", "policy.critic_hidden=[16]"]


def run_dppo(*args, check=True):
    result = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True,
                            timeout=600)
    if check and result.returncode != 0:
        raise AssertionError(f"dppo {' '.join(map(str, args))}: exit {result.returncode}\n"
                             f"{result.stdout}\n{result.stderr}")
    return result


@pytest.fixture(scope="session")
def wang_checkpoint(tmp_path_factory):
    out = tmp_path_factory.mktemp("wang")
    run_dppo("train", "--config", ROOT / "configs" / "risky_bridge_wang.toml", *TINY,
             "--set", "runner.iterations=4", "--out", out)
    return out / "latest.pt"
