#include "dppo/algo/value_losses.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

namespace dppo {
namespace {

// Pairwise definitions, O(B N M): the references the closed forms must equal.
torch::Tensor mean_abs_pairs(const torch::Tensor& a, const torch::Tensor& b) {
  return (a.unsqueeze(2) - b.unsqueeze(1)).abs().mean({1, 2});
}
torch::Tensor energy_pairwise(const torch::Tensor& x, const torch::Tensor& y) {
  return (2 * mean_abs_pairs(x, y) - mean_abs_pairs(x, x) - mean_abs_pairs(y, y)).mean();
}
torch::Tensor quantile_loss_pairwise(const torch::Tensor& theta, const torch::Tensor& y,
                                     double kappa /* 0 = L1 */) {
  const int64_t n = theta.size(1);
  const auto tau = ((torch::arange(n, theta.options()) * 2 + 1) / (2.0 * n)).view({1, n, 1});
  const auto d = y.unsqueeze(1) - theta.unsqueeze(2);
  const auto a = d.abs();
  const auto rho = kappa > 0 ? torch::where(a <= kappa, 0.5 * d * d, kappa * (a - 0.5 * kappa)) : a;
  return ((tau - (d < 0).to(theta.scalar_type())).abs() * rho).mean();
}

torch::Tensor rows(std::vector<std::vector<double>> v) {
  std::vector<torch::Tensor> r;
  for (auto& row : v) r.push_back(torch::tensor(row, torch::kFloat64));
  return torch::stack(r);
}

TEST(EnergyDistance, ZeroForIdenticalSets) {
  const auto x = torch::randn({4, 17}, torch::kFloat64);
  EXPECT_NEAR(energy_distance(x, x).item<double>(), 0.0, 1e-12);
  // the same set in another order is the same distribution
  EXPECT_NEAR(energy_distance(x, x.flip(1)).item<double>(), 0.0, 1e-12);
}

TEST(EnergyDistance, HandComputedExamples) {
  // x = {0, 1}, y = {0.5}: 2 * 0.5 - 0.5 - 0
  EXPECT_NEAR(energy_distance(rows({{0, 1}}), rows({{0.5}})).item<double>(), 0.5, 1e-12);
  // x = {0}, y = {1, 3}: 2 * 2 - 0 - 1
  EXPECT_NEAR(energy_distance(rows({{0}}), rows({{1, 3}})).item<double>(), 3.0, 1e-12);
}

TEST(EnergyDistance, EqualsPairwiseDefinitionWithTiesAndLargeOffsets) {
  auto x = torch::randn({8, 13}, torch::kFloat64) + 1000;
  auto y = torch::randn({8, 21}, torch::kFloat64) + 1000;
  // ties between the sets change no value (gradients there are subgradients, compared below)
  auto tied = y.clone();
  tied.slice(1, 0, 3) = x.slice(1, 0, 3);
  EXPECT_NEAR(energy_distance(x, tied).item<double>(), energy_pairwise(x, tied).item<double>(),
              1e-9);
  x.requires_grad_(true);
  const auto closed = energy_distance(x, y);
  const auto reference = energy_pairwise(x, y);
  EXPECT_NEAR(closed.item<double>(), reference.item<double>(), 1e-9);
  const auto g_closed = torch::autograd::grad({closed}, {x})[0];
  const auto g_reference = torch::autograd::grad({reference}, {x})[0];
  EXPECT_TRUE(torch::allclose(g_closed, g_reference, 1e-9, 1e-12));
}

TEST(EnergyDistance, GradientStepsMovePredictionsTowardTargets) {
  auto x = torch::zeros({2, 10}, torch::requires_grad());
  const auto y = torch::randn({2, 30}) * 0.5 + 3.0;
  torch::optim::Adam adam({x}, 0.05);
  double previous = energy_distance(x, y).item<double>();
  for (int i = 0; i < 500; ++i) {
    adam.zero_grad();
    const auto loss = energy_distance(x, y);
    loss.backward();
    adam.step();
  }
  const double now = energy_distance(x, y).item<double>();
  EXPECT_LT(now, 0.05 * previous);
  EXPECT_NEAR(x.mean().item<double>(), y.mean().item<double>(), 0.1);
}

TEST(QuantileHuber, HandComputed) {
  // theta = 0 (tau 0.5), targets {2, -0.5}: (0.5 * 1.5 + 0.5 * 0.125) / 2
  EXPECT_NEAR(quantile_huber_loss(rows({{0}}), rows({{2, -0.5}}), 1.0).item<double>(), 0.40625,
              1e-12);
  // theta = {0, 1} (tau 0.25, 0.75), target 0.5: both 0.25 * 0.125
  EXPECT_NEAR(quantile_huber_loss(rows({{0, 1}}), rows({{0.5}}), 1.0).item<double>(), 0.03125,
              1e-12);
}

TEST(QuantileL1, HandComputed) {
  // theta = {0, 1}, targets {0.5, 3}: (0.125 + 0.75 + 0.125 + 1.5) / 4
  EXPECT_NEAR(quantile_l1_loss(rows({{0, 1}}), rows({{0.5, 3}})).item<double>(), 0.625, 1e-12);
}

TEST(QuantileLosses, EqualPairwiseDefinitionsWithGradients) {
  for (double kappa : {0.0, 0.3, 1.0, 5.0}) {
    auto theta = (torch::randn({6, 11}, torch::kFloat64) * 2).requires_grad_(true);
    const auto y = torch::randn({6, 19}, torch::kFloat64) * 2 + 50;
    const auto closed =
        kappa > 0 ? quantile_huber_loss(theta + 50, y, kappa) : quantile_l1_loss(theta + 50, y);
    const auto reference = quantile_loss_pairwise(theta + 50, y, kappa);
    EXPECT_NEAR(closed.item<double>(), reference.item<double>(), 1e-9) << kappa;
    const auto g_closed = torch::autograd::grad({closed}, {theta})[0];
    const auto g_reference = torch::autograd::grad({reference}, {theta})[0];
    EXPECT_TRUE(torch::allclose(g_closed, g_reference, 1e-9, 1e-12)) << kappa;
  }
}

TEST(QuantileLosses, MinimisersAreTheTargetQuantiles) {
  // with many targets, the L1 minimiser of output i is the tau_hat_i quantile of the targets
  auto theta = torch::zeros({1, 4}, torch::requires_grad());
  const auto y = torch::linspace(0, 1, 4001).unsqueeze(0);
  torch::optim::Adam adam({theta}, 0.01);
  for (int i = 0; i < 1500; ++i) {
    adam.zero_grad();
    quantile_l1_loss(theta, y).backward();
    adam.step();
  }
  const auto expected = torch::tensor({0.125f, 0.375f, 0.625f, 0.875f});
  EXPECT_TRUE(torch::allclose(theta.squeeze(0), expected, 0, 0.02)) << theta;
}

TEST(ValueLosses, ShapeMismatchIsAnError) {
  EXPECT_THROW(energy_distance(torch::zeros({2, 3}), torch::zeros({3, 3})), c10::Error);
}

}  // namespace
}  // namespace dppo

namespace dppo {
namespace {

TEST(EnergyDistance, Float32IsAccurateForLargeReturns) {
  // training runs in float32: centring keeps the prefix sums small even for returns near 1000
  const auto x = torch::randn({64, 200}, torch::kFloat64) * 3 + 1000;
  const auto y = torch::randn({64, 200}, torch::kFloat64) * 5 + 1001;
  const double reference = energy_distance(x, y).item<double>();
  const double single = energy_distance(x.to(torch::kFloat), y.to(torch::kFloat)).item<double>();
  EXPECT_NEAR(single, reference, 1e-4 * std::abs(reference));
}

}  // namespace
}  // namespace dppo
