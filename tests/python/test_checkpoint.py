"""Checkpoints from Python: metadata, tensors, the policy and its critic, exports that torch loads,
and damaged files refused with the CLI's message."""
import pytest
import torch

import dppo


def test_a_checkpoint_loads_with_its_metadata_and_tensors(wang_checkpoint):
    policy = dppo.load(wang_checkpoint)
    assert (policy.task, policy.algorithm, policy.metric) == ("risky_bridge", "ppo",
                                                              dppo.RiskMetric.wang)
    assert (policy.beta_range.min, policy.beta_range.max) == (-1.5, 1.5)
    assert policy.iteration == 4 and "averse" in policy.sign_convention
    tensors = policy.state_dict()
    assert any(name.startswith("actor") for name in tensors)
    assert all(isinstance(t, torch.Tensor) for t in tensors.values())
    obs = torch.zeros(3, policy.num_obs)
    obs[:, policy.beta_column] = torch.tensor([-1.0, 0.0, 1.0])
    assert policy.act(obs).shape == (3, policy.num_actions)
    quantiles = policy.critic(obs)
    assert quantiles.shape == (3, 16)
    expected = dppo.distorted_value(dppo.RiskMetric.wang, quantiles, obs[:, 2].double())
    torch.testing.assert_close(policy.risk_value(obs), expected)


def test_the_torchscript_export_acts_as_the_checkpoint(wang_checkpoint, tmp_path):
    policy = dppo.load(wang_checkpoint)
    path = tmp_path / "policy.pt"
    policy.export(str(path), "torchscript", with_critic=True)
    module = torch.jit.load(str(path))
    obs = torch.randn(5, policy.num_obs)
    c = policy.beta_column
    without_beta = torch.cat([obs[:, :c], obs[:, c + 1:]], 1)
    torch.testing.assert_close(module(without_beta, obs[:, c:c + 1]), policy.act(obs))
    torch.testing.assert_close(module.quantiles(without_beta, obs[:, c:c + 1]),
                               policy.critic(obs))
    with pytest.raises(ValueError, match="torchscript | onnx | runtime"):
        policy.export(str(tmp_path / "x"), "zip")


def test_a_damaged_checkpoint_is_refused_without_crashing(wang_checkpoint, tmp_path):
    damaged = tmp_path / "damaged.pt"
    data = bytearray(wang_checkpoint.read_bytes())
    data[len(data) // 2] ^= 0x40
    damaged.write_bytes(bytes(data))
    with pytest.raises(RuntimeError, match="damaged.pt"):
        dppo.load(damaged)
    with pytest.raises(RuntimeError, match="missing.pt"):
        dppo.load(tmp_path / "missing.pt")
    with pytest.raises(ValueError, match=r"expected shape \(batch, 3\)"):
        dppo.load(wang_checkpoint).act(torch.zeros(2, 5))
