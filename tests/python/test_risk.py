"""The risk metrics, value losses and rollout targets from Python: the library's functions against
their definitions written here, and their gradients under torch.autograd.gradcheck (float64)."""
import math
from statistics import NormalDist

import pytest
import torch

import dppo
from conftest import run_dppo

Phi = NormalDist()


def test_wang_weights_are_the_closed_form():
    n, beta = 10, 0.75
    w = dppo.distortion_weights(dppo.RiskMetric.wang, torch.tensor([beta]), n)[0]
    g = [0.0] + [Phi.cdf(Phi.inv_cdf(k / n) + beta) for k in range(1, n)] + [1.0]
    expected = torch.tensor([g[k + 1] - g[k] for k in range(n)], dtype=torch.float64)
    torch.testing.assert_close(w, expected, atol=1e-12, rtol=0)
    assert dppo.distort(dppo.RiskMetric.wang, beta, 0.3) == pytest.approx(
        Phi.cdf(Phi.inv_cdf(0.3) + beta), abs=1e-12)
    # the sign convention: beta > 0 puts more weight on the low quantiles (averse)
    assert w[0] > 1 / n > w[-1]
    assert "averse" in dppo.sign_convention(dppo.RiskMetric.wang)


def test_every_config_metric_is_a_member_and_pow_weights_are_the_closed_form():
    doc = next(line for line in run_dppo("config").stdout.splitlines()
               if line.startswith("# risk metric"))
    names = doc.split("(one of: ", 1)[1].rstrip(")").split(", ")
    assert sorted(names) == sorted(dppo.RiskMetric.__members__)
    u = torch.arange(9, dtype=torch.float64) / 8
    w = dppo.distortion_weights(dppo.RiskMetric.pow, torch.tensor([-2.0]), 8)[0]
    torch.testing.assert_close(w, (1 - (1 - u[1:]) ** 3) - (1 - (1 - u[:-1]) ** 3), rtol=0,
                               atol=1e-12)
    assert "averse" in dppo.sign_convention(dppo.RiskMetric.pow)


def test_cvar_value_is_the_mean_of_the_lower_tail():
    q = torch.tensor([[5.0, 1.0, 3.0, 2.0, 4.0, 0.0, 9.0, 8.0, 7.0, 6.0]], dtype=torch.float64)
    v = dppo.distorted_value(dppo.RiskMetric.cvar, q, torch.tensor([0.3], dtype=torch.float64))
    assert v.item() == pytest.approx(1.0)  # mean of 0, 1, 2


def test_distorted_value_with_and_without_autograd_agree_and_gradcheck():
    torch.manual_seed(0)
    q = torch.randn(6, 20, dtype=torch.float64)
    beta = torch.linspace(-1.5, 1.5, 6, dtype=torch.float64)
    plain = dppo.distorted_value(dppo.RiskMetric.wang, q, beta)
    q.requires_grad_(True)
    torch.testing.assert_close(dppo.distorted_value(dppo.RiskMetric.wang, q, beta), plain)
    assert torch.autograd.gradcheck(lambda x: dppo.distorted_value(dppo.RiskMetric.wang, x, beta),
                                    (q,))


def pairwise_energy(x, y):
    d = lambda a, b: (a.unsqueeze(2) - b.unsqueeze(1)).abs().mean((1, 2))  # noqa: E731
    return (2 * d(x, y) - d(x, x) - d(y, y)).mean()


def pairwise_quantile(x, y, kappa):
    n = x.shape[1]
    tau = (2 * torch.arange(n, dtype=x.dtype) + 1) / (2 * n)
    diff = y.unsqueeze(1) - x.unsqueeze(2)  # [B, N, M]: target_j - pred_i
    weight = (tau.view(1, -1, 1) - (diff < 0).to(x.dtype)).abs()
    if kappa is None:
        loss = diff.abs()
    else:
        loss = torch.where(diff.abs() <= kappa, 0.5 * diff ** 2, kappa * (diff.abs() - 0.5 * kappa))
    return (weight * loss).mean()


LOSSES = {
    "energy": (dppo.energy_distance, pairwise_energy),
    "huber": (lambda x, y: dppo.quantile_huber_loss(x, y, 1.0),
              lambda x, y: pairwise_quantile(x, y, 1.0)),
    "l1": (dppo.quantile_l1_loss, lambda x, y: pairwise_quantile(x, y, None)),
}


@pytest.mark.parametrize("name", LOSSES)
def test_value_losses_equal_their_pairwise_definitions_and_gradcheck(name):
    ours, definition = LOSSES[name]
    torch.manual_seed(1)
    x = (2 * torch.randn(5, 12, dtype=torch.float64)).requires_grad_(True)
    y = 2 * torch.randn(5, 9, dtype=torch.float64)
    torch.testing.assert_close(ours(x, y), definition(x, y), atol=1e-10, rtol=1e-10)
    assert torch.autograd.gradcheck(lambda p: ours(p, y), (x,))


def test_gae_and_sr_lambda_targets_on_a_rollout():
    T, E, M, gamma = 4, 2, 3, 0.9
    rewards = torch.tensor([[1.0, 0.0], [2.0, 1.0], [0.0, 1.0], [1.0, 3.0]])
    terminated = torch.zeros(T, E)
    terminated[1, 1] = 1  # env 1 falls at step 1
    done = terminated.clone()
    values = torch.zeros(T, E)
    next_values = torch.zeros(T, E)
    adv = dppo.generalized_advantages(rewards, values, next_values, terminated, done, gamma, 1.0)
    # with zero values, GAE(1) is the discounted reward to the episode's end
    assert adv[0, 0].item() == pytest.approx(1 + 0.9 * 2 + 0.81 * 0 + 0.729 * 1)
    assert adv[0, 1].item() == pytest.approx(0 + 0.9 * 1)
    assert adv[2, 1].item() == pytest.approx(1 + 0.9 * 3)
    samples = torch.full((T, E, M), 10.0)
    next_samples = torch.full((T, E, M), 10.0)
    one_step = dppo.sr_lambda_targets(rewards, samples, next_samples, terminated, done, gamma, 0.0)
    expected = rewards.unsqueeze(2) + gamma * (1 - terminated.unsqueeze(2)) * 10.0
    torch.testing.assert_close(one_step, expected.expand(T, E, M))
    full = dppo.sr_lambda_targets(rewards, samples, next_samples, terminated, done, gamma, 1.0)
    assert full[0, 0, 0].item() == pytest.approx(1 + 0.9 * 2 + 0 + 0.729 * 1 + 0.9 ** 4 * 10,
                                                 rel=1e-6)
    assert full[0, 1, 0].item() == pytest.approx(0 + 0.9 * 1, rel=1e-6)


def test_bad_metric_name_is_refused():
    with pytest.raises(ValueError, match="wang"):
        dppo.metric("wnag")
    assert dppo.metric("cvar") == dppo.RiskMetric.cvar


@pytest.mark.parametrize("name", ["energy", "huber"])
def test_200_quantiles_fit_a_bimodal_return_and_wang_weights_its_fall_mode(name):
    """A return that is a fall (0) 30% of the time and a walk (10) otherwise: the critic's
    quantiles, trained by the loss on sampled targets as in DPPO, must hold a fall mode of 30%
    of their mass, which Wang at beta = +1.5 then weights as 83.5% likely (-1.5: 2.2%)."""
    loss = LOSSES[name][0]
    torch.manual_seed(0)
    theta = torch.full((1, 200), 5.0, requires_grad=True)
    optimiser = torch.optim.Adam([theta], lr=0.05)
    for _ in range(1500):
        target = torch.where(torch.rand(1, 100) < 0.3, 0.0, 10.0)
        optimiser.zero_grad()
        loss(theta, target).backward()
        optimiser.step()
    q = theta.detach().double()
    assert (q < 5).double().mean().item() == pytest.approx(0.3, abs=0.03)
    for beta, fall_weight in [(1.5, 0.835), (-1.5, 0.022)]:
        value = dppo.distorted_value(dppo.RiskMetric.wang, q, torch.tensor([beta])).item()
        assert 1 - value / 10 == pytest.approx(fall_weight, abs=0.04)


def test_batched_metrics_refuse_betas_and_sizes_that_do_not_fit():
    # a beta shorter than the batch was read out of bounds (SIGSEGV); 1e9 quantiles took 24 GB
    q = torch.randn(1000, 8)
    for beta in (torch.zeros(1), torch.zeros(1001), torch.zeros(1000, 1)):
        with pytest.raises(ValueError, match="beta"):
            dppo.distorted_value(dppo.RiskMetric.wang, q, beta)
    with pytest.raises(ValueError, match="quantiles"):
        dppo.distortion_weights(dppo.RiskMetric.wang, torch.zeros(3), 10**9)
    for bad in (0.0, 2.0, float("nan")):
        with pytest.raises(ValueError, match="beta"):
            dppo.distortion_weights(dppo.RiskMetric.cvar, torch.tensor([bad]), 8)
