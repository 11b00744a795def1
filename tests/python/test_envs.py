"""The tasks as vectorised envs: spaces, auto-reset, determinism, equality with `dppo eval`,
per-env beta, bad input, and the GIL released while the envs step."""
import json
import threading
import tomllib

import numpy as np
import pytest
import torch

import dppo
from conftest import run_dppo


def random_actions(env, rng):
    return rng.normal(0, 0.5, env.action_space.shape).astype(np.float32)


@pytest.mark.parametrize("task", dppo.task_names())
def test_every_task_steps_with_the_declared_spaces(task):
    env = dppo.make_env(task, num_envs=4, threads=1)
    obs, info = env.reset(seed=3)
    assert obs.shape == env.observation_space.shape == (4,) + env.single_observation_space.shape
    assert obs.dtype == np.float32 and info == {}
    rng = np.random.default_rng(0)
    for _ in range(5):
        obs, reward, terminated, truncated, info = env.step(random_actions(env, rng))
        assert obs.shape == (4, env.single_observation_space.shape[0])
        assert reward.shape == terminated.shape == truncated.shape == (4,)
        assert terminated.dtype == bool and truncated.dtype == bool
        assert np.all(np.isfinite(obs)) and np.all(np.isfinite(reward))
        assert env.observation_space.contains(obs)


def test_same_seed_and_actions_give_bit_identical_rollouts():
    def rollout():
        env = dppo.make_env("locomotion_rough", num_envs=8, threads=2)
        obs, _ = env.reset(seed=5)
        rng = np.random.default_rng(1)
        out = [obs]
        for _ in range(30):
            obs, reward, *_ = env.step(random_actions(env, rng))
            out += [obs, reward]
        return out

    for a, b in zip(rollout(), rollout()):
        assert np.array_equal(a, b)


def test_auto_reset_reports_the_final_observation_and_the_episode():
    env = dppo.make_env("risky_bridge", num_envs=16)
    obs, _ = env.reset(seed=2)
    rng = np.random.default_rng(4)
    returns = np.zeros(16)
    for _ in range(400):
        obs, reward, terminated, truncated, info = env.step(random_actions(env, rng))
        returns += reward
        done = terminated | truncated
        if done.any():
            assert np.array_equal(info["_final_obs"], done)
            assert np.array_equal(info["_episode"], done)
            episode = info["episode"]
            np.testing.assert_allclose(episode["r"][done], returns[done], rtol=1e-5)
            assert np.all(episode["l"][done] > 0) and set(env.episode_metrics) <= set(episode)
            # the final observation is the ended episode's, obs the next episode's first
            assert not np.array_equal(info["final_obs"][done], obs[done])
            returns[done] = 0
            return
    pytest.fail("no episode ended in 400 steps")


def test_python_rollout_equals_dppo_eval(wang_checkpoint, tmp_path):
    """The env and the policy driven from Python give exactly `dppo eval`'s numbers."""
    episodes, beta, seed = 64, 0.5, 11
    table = tmp_path / "eval.json"
    run_dppo("eval", "--checkpoint", wang_checkpoint, "--episodes", episodes,
             f"--betas={beta}", "--seed", seed, "--out", table)
    row = json.loads(table.read_text())[0]

    policy = dppo.load(wang_checkpoint)
    config = tmp_path / "config.toml"
    config.write_text(policy.config_toml)
    env = dppo.make_env(policy.task, num_envs=episodes, config=config, evaluation=True,
                        beta=beta)
    obs, _ = env.reset(seed=seed)
    first = {}
    while len(first) < episodes:
        actions = policy.act(torch.from_numpy(obs)).numpy()
        obs, _, _, _, info = env.step(actions)
        if "episode" in info:
            for i in np.flatnonzero(info["_episode"]):
                first.setdefault(i, (info["episode"]["r"][i], info["episode"]["fell"][i]))
    returns, falls = zip(*first.values())
    assert np.mean(returns) == pytest.approx(row["mean_return"], abs=1e-9)
    assert np.mean(falls) == pytest.approx(row["fall_rate"], abs=1e-12)


def test_betas_are_held_per_env_and_checked():
    env = dppo.make_env("risky_bridge", num_envs=3)
    env.reset(seed=1)
    env.set_betas([-1.0, 0.0, 1.25])
    np.testing.assert_array_equal(env.betas, [-1.0, 0.0, 1.25])
    rng = np.random.default_rng(0)
    for _ in range(300):  # across episode ends: a held beta stays
        obs, *_ = env.step(random_actions(env, rng))
    np.testing.assert_allclose(obs[:, env.beta_column], [-1.0, 0.0, 1.25])
    with pytest.raises(ValueError, match="valid range"):
        env.set_betas(float("nan"))
    with pytest.raises(ValueError, match="expected 3 values"):
        env.set_betas([0.0, 1.0])
    with pytest.raises(ValueError, match="no beta"):
        dppo.make_env("pendulum", num_envs=1).set_betas(0.0)


def test_bad_input_raises_clear_errors():
    env = dppo.make_env("risky_bridge", num_envs=2)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"expected shape \(2, 2\), got \(2, 3\)"):
        env.step(np.zeros((2, 3), np.float32))
    with pytest.raises(TypeError, match="float32"):
        env.step(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="not finite at env 1, column 0"):
        env.step(np.array([[0, 0], [np.nan, 0]], np.float32))
    with pytest.raises(ValueError, match="locomotion_rough"):
        dppo.make_env("no_such_task")
    with pytest.raises(dppo.ConfigError, match="ppo.learning_rat"):
        dppo.make_env("risky_bridge", set={"ppo.learning_rat": 1e-3})
    with pytest.raises(dppo.ConfigError, match="missing.toml"):
        dppo.make_env("risky_bridge", config="missing.toml")


def test_the_gil_is_released_while_the_envs_step():
    env = dppo.make_env("locomotion_rough", num_envs=512, threads=1)
    env.reset(seed=0)
    actions = np.zeros(env.action_space.shape, np.float32)
    stepping = threading.Thread(target=lambda: [env.step(actions) for _ in range(3)])
    count = 0
    stepping.start()
    while stepping.is_alive():
        count += 1
    stepping.join()
    # with the GIL held for the ~0.5 s of C++ stepping this loop would barely run
    assert count > 100_000


def test_one_env_stepped_from_two_threads_is_safe():
    # two threads stepping one env crashed it (SIGSEGV, 3 of 3); now the second waits its turn
    env = dppo.make_env("locomotion_rough", num_envs=8, threads=1)
    env.reset(seed=1)
    errors = []

    def run():
        try:
            actions = np.zeros(env.action_space.shape, dtype=np.float32)
            for _ in range(25):
                obs = env.step(actions)[0]
                assert np.isfinite(obs).all()
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=run) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors


def test_arguments_are_checked_not_truncated():
    # each of these was silently accepted: a truncated float, a second key injected, NaN in the
    # observations, a limit bypassed, a replayed reset, a call after close
    env = dppo.make_env("risky_bridge", num_envs=2, set={"ppo.gamma": np.float32(0.99)})
    assert tomllib.loads(env.config_toml)["ppo"]["gamma"] == 0.99
    bad = [({"num_envs": 3.7}, TypeError), ({"num_envs": 2_000_000}, ValueError),
           ({"set": {"ppo.gamma\nppo.lambda": 1}}, ValueError), ({"beta": float("nan")}, ValueError),
           ({"set": {"ppo.gamma": float("inf")}}, ValueError)]
    for kwargs, error in bad:
        with pytest.raises(error):
            dppo.make_env("risky_bridge", **({"num_envs": 2} | kwargs))
    with pytest.raises(RuntimeError, match="before reset"):
        env.step(np.zeros(env.action_space.shape, np.float32))
    first = env.reset(seed=1)[0]
    assert not np.array_equal(first, env.reset()[0])  # new episodes, as Gymnasium's reset()
    assert np.array_equal(first, env.reset(seed=1)[0])
    with pytest.raises(TypeError):
        env.reset(seed=1.9)
    with pytest.raises(ValueError):
        env.set_trained_steps(-5)
    env.close()
    with pytest.raises(RuntimeError, match="closed"):
        env.reset(seed=1)


def test_step_takes_torch_tensors_and_any_memory_order():
    # rsl_rl hands step() torch tensors; a Fortran-ordered array is copied to C order
    env = dppo.make_env("risky_bridge", num_envs=3)
    twin = dppo.make_env("risky_bridge", num_envs=3)
    env.reset(seed=4), twin.reset(seed=4)
    rng = np.random.default_rng(0)
    for _ in range(5):
        a = rng.normal(0, 0.5, env.action_space.shape).astype(np.float32)
        got = env.step(torch.from_numpy(a))
        want = twin.step(np.asfortranarray(a))
        for x, y in zip(got[:4], want[:4]):
            assert np.array_equal(x, y)
