#include "dppo/risk/distortion.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <numeric>

#include "dppo/risk/distortion_tensor.h"

namespace dppo {
namespace {

TEST(Distortion, CvarHalfOverFiveQuantiles) {
  const auto w = distortion_weights(RiskMetric::kCvar, 0.5, 5);
  const std::vector<double> expected = {0.4, 0.4, 0.2, 0.0, 0.0};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(w[i], expected[i], 1e-12) << i;
}

TEST(Distortion, WangZeroAndNeutralAreUniform) {
  for (auto metric : {RiskMetric::kWang, RiskMetric::kNeutral}) {
    for (double w : distortion_weights(metric, 0.0, 7)) EXPECT_NEAR(w, 1.0 / 7, 1e-12);
  }
  for (double w : distortion_weights(RiskMetric::kCvar, 1.0, 9)) EXPECT_NEAR(w, 1.0 / 9, 1e-12);
}

TEST(Distortion, WeightsAreNonNegativeAndSumToOne) {
  for (auto [metric, beta] : std::vector<std::pair<RiskMetric, double>>{{RiskMetric::kWang, -1.5},
                                                                        {RiskMetric::kWang, 0.7},
                                                                        {RiskMetric::kCvar, 0.13},
                                                                        {RiskMetric::kCvar, 0.99},
                                                                        {RiskMetric::kVar, 0.3},
                                                                        {RiskMetric::kVar, 1.0}}) {
    const auto w = distortion_weights(metric, beta, 200);
    EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), 1.0, 1e-12);
    for (double x : w) EXPECT_GE(x, 0.0);
  }
}

TEST(Distortion, AverseWeightsFavourLowQuantiles) {
  // the weighted mean rank falls below the uniform mean rank for averse betas
  const auto mean_rank = [](const std::vector<double>& w) {
    double r = 0;
    for (size_t i = 0; i < w.size(); ++i) r += w[i] * i;
    return r;
  };
  const double uniform = (50 - 1) / 2.0;
  EXPECT_LT(mean_rank(distortion_weights(RiskMetric::kWang, 1.0, 50)), uniform - 5);
  EXPECT_GT(mean_rank(distortion_weights(RiskMetric::kWang, -1.0, 50)), uniform + 5);
  EXPECT_LT(mean_rank(distortion_weights(RiskMetric::kCvar, 0.3, 50)), uniform - 5);
  EXPECT_LT(mean_rank(distortion_weights(RiskMetric::kPow, -2.0, 50)), uniform - 5);
  EXPECT_GT(mean_rank(distortion_weights(RiskMetric::kPow, 2.0, 50)), uniform + 5);
  // more averse, lower value
  const std::vector<double> q = {-3, -1, 0, 2, 5, 9};
  EXPECT_LT(distorted_value(RiskMetric::kWang, 1.5, q), distorted_value(RiskMetric::kWang, 0.5, q));
  EXPECT_LT(distorted_value(RiskMetric::kWang, 0.5, q),
            distorted_value(RiskMetric::kWang, -0.5, q));
}

TEST(Distortion, WangMatchesClosedFormOnTwoQuantiles) {
  // n = 2: weights [Phi(beta), 1 - Phi(beta)] since Phi^-1(0.5) = 0
  const auto w = distortion_weights(RiskMetric::kWang, 0.8, 2);
  EXPECT_NEAR(w[0], normal_cdf(0.8), 1e-12);
  EXPECT_NEAR(normal_cdf(0.8), 0.7881446014166034, 1e-12);
}

// IQN's Pow reads the quantile at b(tau); the CDF distortion is b^-1 in closed form
TEST(Distortion, PowWeightsAreTheClosedForm) {
  const int n = 10;
  for (double beta : {-2.0, -0.5, 0.0, 1.5, 30.0}) {
    const auto g = [beta](double tau) {
      return beta >= 0 ? std::pow(tau, 1 + beta) : 1 - std::pow(1 - tau, 1 - beta);
    };
    const auto w = distortion_weights(RiskMetric::kPow, beta, n);
    for (int k = 1; k <= n; ++k) {
      EXPECT_NEAR(w[k - 1], g(double(k) / n) - g(double(k - 1) / n), 1e-12) << beta << " " << k;
    }
  }
  EXPECT_NEAR(distortion_weights(RiskMetric::kPow, -2.0, 2)[0], 0.875, 1e-12);  // 1 - 0.5^3
}

// CPW reads the quantile at w_eta(tau): the cumulative weights are w_eta^-1 of k / n to 1e-12,
// i.e. w_eta (increasing) brackets k / n between the sums -+ 1e-12 (w_eta itself is too steep
// near 0 and 1 at small eta to compare its values)
TEST(Distortion, CpwWeightsInvertTverskyKahneman) {
  const int n = 50;
  for (double eta : {0.3, 0.5, 0.71, 1.0, 1.5}) {
    const auto w = distortion_weights(RiskMetric::kCpw, eta, n);
    double cumulative = 0;
    for (int k = 1; k <= n; ++k) {
      EXPECT_GE(w[k - 1], 0.0);
      cumulative += w[k - 1];
      const double u = double(k) / n;
      EXPECT_LE(tversky_kahneman(eta, std::max(cumulative - 1e-12, 0.0)), u) << eta << " " << k;
      EXPECT_GE(tversky_kahneman(eta, std::min(cumulative + 1e-12, 1.0)), u) << eta << " " << k;
    }
    EXPECT_NEAR(cumulative, 1.0, 1e-12);
  }
  for (double x : distortion_weights(RiskMetric::kCpw, 1.0, 7)) EXPECT_NEAR(x, 1.0 / 7, 1e-12);
  // w_0.71(0.5) = 0.5^0.71 / (2 0.5^0.71)^(1 / 0.71), and eta < 1 moves weight off both tails
  EXPECT_NEAR(tversky_kahneman(0.71, 0.5),
              std::pow(0.5, 0.71) / std::pow(2 * std::pow(0.5, 0.71), 1 / 0.71), 1e-15);
  const auto middle = distortion_weights(RiskMetric::kCpw, 0.71, n);
  EXPECT_LT(middle.front(), 1.0 / n);
  EXPECT_LT(middle.back(), 1.0 / n);
  EXPECT_GT(middle[n / 2], 1.0 / n);
}

TEST(Distortion, NormalQuantileInvertsCdf) {
  for (double p : {1e-9, 1e-4, 0.01, 0.3, 0.5, 0.77, 0.999, 1 - 1e-9}) {
    EXPECT_NEAR(normal_cdf(normal_quantile(p)), p, 1e-12 + 1e-9 * p);
  }
}

TEST(Distortion, VarPicksTheQuantile) {
  EXPECT_DOUBLE_EQ(distorted_value(RiskMetric::kVar, 0.5, {4, 1, 3, 2}), 2.0);
  EXPECT_DOUBLE_EQ(distorted_value(RiskMetric::kVar, 1.0, {4, 1, 3, 2}), 4.0);
}

TEST(Distortion, InvalidInputsAreRejected) {
  EXPECT_THROW(parse_risk_metric("wangg"), std::invalid_argument);
  EXPECT_THROW(distortion_weights(RiskMetric::kCvar, 0.0, 5), std::invalid_argument);
  EXPECT_THROW(distortion_weights(RiskMetric::kCvar, 1.5, 5), std::invalid_argument);
  EXPECT_THROW(distortion_weights(RiskMetric::kCpw, 0.2, 5), std::invalid_argument);
  EXPECT_THROW(distortion_weights(RiskMetric::kPow, 51.0, 5), std::invalid_argument);
}

TEST(Distortion, TensorVersionMatchesScalar) {
  const std::vector<double> betas = {-1.5, -0.2, 0.0, 0.9, 1.5};
  const auto quantiles = torch::randn({5, 33}, torch::kFloat64);
  for (auto [metric, scale] :
       std::vector<std::pair<RiskMetric, double>>{{RiskMetric::kWang, 1.0},
                                                  {RiskMetric::kCvar, 0.0},
                                                  {RiskMetric::kNeutral, 1.0},
                                                  {RiskMetric::kPow, 1.0},
                                                  {RiskMetric::kCpw, 0.0}}) {
    std::vector<double> b = betas;
    if (metric == RiskMetric::kCvar) b = {0.05, 0.2, 0.5, 0.77, 1.0};
    if (metric == RiskMetric::kCpw) b = {0.3, 0.5, 0.71, 1.0, 1.5};
    const auto beta = torch::tensor(b, torch::kFloat64);
    const auto w = distortion_weights(metric, beta, 33);
    const auto values = distorted_value(metric, quantiles, beta);
    for (int i = 0; i < 5; ++i) {
      const auto expected = distortion_weights(metric, b[i], 33);
      for (int k = 0; k < 33; ++k) EXPECT_NEAR(w[i][k].item<double>(), expected[k], 1e-9);
      std::vector<double> q(quantiles[i].data_ptr<double>(), quantiles[i].data_ptr<double>() + 33);
      EXPECT_NEAR(values[i].item<double>(), distorted_value(metric, b[i], q), 1e-9);
    }
  }
}

// Rows share betas (an env keeps its beta over a rollout); the fused path without autograd and the
// differentiable one agree with the scalar definition, and the gradient is the weight of each
// quantile's rank.
TEST(Distortion, RowsSharingBetasGiveTheSameValuesOnBothPaths) {
  const std::vector<double> b = {0.5, -1.0, 0.5, 1.2, -1.0, 0.5};
  const auto beta = torch::tensor(b, torch::kFloat32);
  const auto quantiles = torch::randn({6, 17});
  const auto fast = distorted_value(RiskMetric::kWang, quantiles, beta);
  const auto q = quantiles.clone().requires_grad_();
  const auto differentiable = distorted_value(RiskMetric::kWang, q, beta);
  differentiable.sum().backward();
  ASSERT_TRUE(differentiable.requires_grad());
  for (int i = 0; i < 6; ++i) {
    std::vector<double> row(17);
    for (int k = 0; k < 17; ++k) row[k] = quantiles[i][k].item<double>();
    const double expected = distorted_value(RiskMetric::kWang, b[i], row);
    EXPECT_NEAR(fast[i].item<double>(), expected, 1e-5);
    EXPECT_NEAR(differentiable[i].item<double>(), expected, 1e-5);
    const auto weights = distortion_weights(RiskMetric::kWang, b[i], 17);
    const auto rank = quantiles[i].argsort().argsort();
    for (int k = 0; k < 17; ++k) {
      EXPECT_NEAR(q.grad()[i][k].item<double>(), weights[rank[k].item<int64_t>()], 1e-6);
    }
  }
}

// The batched metrics check their arguments: a beta shorter than the batch was read out of
// bounds (a crash from Python), n = 1e9 quantiles ran out of memory, a NaN or out-of-range beta
// gave NaN or weights that do not sum to 1.
TEST(DistortionTensor, RefusesBetasAndSizesThatDoNotFit) {
  const auto q = torch::randn({1000, 8});
  EXPECT_THROW(distorted_value(RiskMetric::kWang, q, torch::zeros({1})), std::invalid_argument);
  EXPECT_THROW(distorted_value(RiskMetric::kWang, q, torch::zeros({1001})), std::invalid_argument);
  EXPECT_THROW(distorted_value(RiskMetric::kWang, q, torch::zeros({1000, 1})),
               std::invalid_argument);
  EXPECT_THROW(distorted_value(RiskMetric::kWang, torch::randn({8}), torch::zeros({8})),
               std::invalid_argument);
  EXPECT_EQ(distorted_value(RiskMetric::kWang, q, torch::zeros({1000})).size(0), 1000);
  const auto three = torch::zeros({3});
  EXPECT_THROW(distortion_weights(RiskMetric::kWang, three, 1000000000), std::invalid_argument);
  EXPECT_THROW(distortion_weights(RiskMetric::kWang, three, 0), std::invalid_argument);
  EXPECT_THROW(distortion_weights(RiskMetric::kWang, torch::zeros({2, 2}), 4),
               std::invalid_argument);
  EXPECT_THROW(distortion_weights(RiskMetric::kWang, torch::full({2}, NAN), 4),
               std::invalid_argument);
  EXPECT_THROW(distortion_weights(RiskMetric::kCvar, torch::zeros({1}), 4), std::invalid_argument);
  EXPECT_THROW(distortion_weights(RiskMetric::kCvar, torch::full({1}, 2.0), 4),
               std::invalid_argument);
  try {
    distorted_value(RiskMetric::kCvar, torch::randn({2, 4}), torch::tensor({0.5, 5.0}));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("[1e-06, 1]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dppo
