"""dppo.rsl_rl.VecEnv against rsl_rl's VecEnv contract (rsl_rl itself is not needed): attributes,
shapes and dtypes, dones and time-outs at auto-reset, legged_gym's episode extras, and a rollout
bit-identical to the plain env's."""
import numpy as np
import pytest
import torch

import dppo
from dppo.rsl_rl import VecEnv


def actions_for(env, seed, steps):
    generator = torch.Generator().manual_seed(seed)
    return [torch.randn(env.num_envs, env.num_actions, generator=generator) * 0.5
            for _ in range(steps)]


@pytest.mark.parametrize("task", dppo.task_names())
def test_the_contract_attributes_and_types(task):
    env = VecEnv(task, num_envs=4, seed=3)
    obs, extras = env.get_observations()
    assert obs.shape == (4, env.num_obs) and obs.dtype == torch.float32
    assert env.num_privileged_obs == env.num_obs and env.device == "cpu"
    assert env.max_episode_length > 0 and env.cfg["task"] == task
    assert extras["observations"] == {} and extras["time_outs"].shape == (4,)
    assert env.episode_length_buf.dtype == torch.long
    obs, rewards, dones, extras = env.step(actions_for(env, 0, 1)[0])
    assert obs.shape == (4, env.num_obs) and obs.dtype == torch.float32
    assert rewards.shape == dones.shape == extras["time_outs"].shape == (4,)
    assert rewards.dtype == dones.dtype == extras["time_outs"].dtype == torch.float32
    assert torch.equal(env.get_observations()[0], obs)


def test_a_rollout_is_the_plain_envs_bit_for_bit():
    adapter = VecEnv("locomotion_rough", num_envs=6, threads=2, seed=11)
    plain = dppo.make_env("locomotion_rough", num_envs=6, threads=2)
    obs, _ = plain.reset(seed=11)
    assert np.array_equal(adapter.get_observations()[0].numpy(), obs)
    for actions in actions_for(adapter, 2, 40):
        a_obs, a_rewards, a_dones, a_extras = adapter.step(actions)
        obs, reward, terminated, truncated, _ = plain.step(actions.numpy())
        assert np.array_equal(a_obs.numpy(), obs) and np.array_equal(a_rewards.numpy(), reward)
        assert np.array_equal(a_dones.numpy(), (terminated | truncated).astype(np.float32))
        assert np.array_equal(a_extras["time_outs"].numpy(), truncated.astype(np.float32))


def test_time_outs_are_dones_and_the_episode_clock_restarts():
    # risky_bridge's episodes end by the time limit when the policy stands still
    env = VecEnv("risky_bridge", num_envs=8, seed=1)
    still = torch.zeros(env.num_envs, env.num_actions)
    saw_time_out = False
    for step in range(1, 3 * env.max_episode_length):
        _, _, dones, extras = env.step(still)
        time_outs = extras["time_outs"].bool()
        assert torch.all(dones.bool()[time_outs])  # a time-out is a done
        if time_outs.any():
            saw_time_out = True
            assert step % env.max_episode_length == 0
        assert torch.all(env.episode_length_buf[dones.bool()] == 0)
        assert torch.all(env.episode_length_buf < env.max_episode_length)
    assert saw_time_out


def test_episode_extras_are_legged_gyms_means_over_the_ended_episodes():
    env = VecEnv("locomotion_flat", num_envs=32, threads=2, seed=4,
                 set={"locomotion.episode_length": 0.2})
    names = set()
    for actions in actions_for(env, 5, 3 * env.max_episode_length):
        _, _, dones, extras = env.step(actions)
        if dones.any():
            names = set(extras["episode"])
            assert all(v.dim() == 0 and torch.isfinite(v) for v in extras["episode"].values())
        else:
            assert "episode" not in extras
    assert "terrain_level" in names and "rew_tracking_lin_vel" in names
    assert not any(name.startswith("reward/") for name in names)


def test_beta_is_named_and_held_through_the_adapter():
    env = VecEnv("locomotion_flat", num_envs=4, seed=2)
    env.set_betas(1.5)
    obs, *_ = env.step(torch.zeros(4, env.num_actions))
    assert torch.all(obs[:, env.beta_column] == 1.5)


def test_the_runner_cannot_rewrite_the_task_clock_or_ask_for_an_unknown_format():
    env = VecEnv("pendulum", num_envs=2)
    with pytest.raises(RuntimeError, match="init_at_random_ep_len=False"):
        env.episode_length_buf = torch.zeros(2, dtype=torch.long)
    with pytest.raises(ValueError, match="tensor, tensordict"):
        VecEnv("pendulum", num_envs=2, observations="dict")


def test_actions_other_than_contiguous_float32_tensors():
    env = VecEnv("risky_bridge", num_envs=4)
    transposed = torch.zeros(env.num_actions, 4).t()  # another memory order: copied
    env.step(transposed)
    with pytest.raises(TypeError, match="float32"):
        env.step(torch.zeros(4, env.num_actions, dtype=torch.float64))
