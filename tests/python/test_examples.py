"""Every example runs at a tiny size and prints its figures: an example that crashes, or whose
output loses its numbers, fails here (the examples are what users copy first)."""
import os
import pathlib
import re
import subprocess
import sys

from conftest import BINARY, ROOT, run_dppo

BUILD = pathlib.Path(BINARY).resolve().parent
NUMBER = r"[-+]?\d+\.\d+"


def run_example(script, *args):
    env = dict(os.environ, PYTHONPATH=str(BUILD / "python"))
    result = subprocess.run([sys.executable, str(ROOT / "examples" / "python" / script),
                             *map(str, args)], cwd=ROOT, env=env, capture_output=True, text=True,
                            timeout=600)
    assert result.returncode == 0, f"{script}: exit {result.returncode}\n{result.stderr}"
    return result.stdout


def test_evaluating_the_shipped_policy_prints_a_row_per_beta():
    out = run_example("evaluate_shipped_policy.py", "--episodes", 2, "--threads", 1)
    for beta in ("-1.5", "+0.0", "+1.5"):
        assert re.search(rf"beta {re.escape(beta)}: return +{NUMBER} \(\+- {NUMBER}\), falls "
                         rf"{NUMBER}, velocity error {NUMBER}", out), out


def test_ppo_written_in_python_trains_and_evaluates():
    out = run_example("ppo_risky_bridge.py", "--iterations", 2, "--envs", 16, "--steps", 8,
                      "--episodes", 4)
    assert re.search(rf"evaluation, beta 0, 4 episodes: mean return {NUMBER} \(\+- {NUMBER}\), "
                     rf"fall rate {NUMBER}", out), out


def test_the_rsl_rl_runner_trains_or_says_rsl_rl_is_missing():
    out = run_example("rsl_rl_runner.py", "--iterations", 1, "--envs", 16, "--log-dir", "")
    assert "rsl_rl is not importable" in out or re.search(NUMBER, out), out


def test_the_runtime_control_loop_drives_an_exported_policy(wang_checkpoint, tmp_path):
    policy = tmp_path / "policy.bin"
    run_dppo("export", "--checkpoint", wang_checkpoint, "--format", "runtime", "--out", policy)
    result = subprocess.run([str(BUILD / "examples" / "runtime_control_loop"), str(policy), "0.5"],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert re.search(r"policy: \d+ inputs \+ beta, \d+ actions; beta = 0.50", result.stdout)
    assert re.search(rf"tick \d+: action\[0\] = {NUMBER}", result.stdout), result.stdout
