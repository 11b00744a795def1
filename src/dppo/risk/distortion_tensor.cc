#include "dppo/risk/distortion_tensor.h"

#include <torch/torch.h>

#include <cmath>

namespace dppo {

namespace {

// g_beta(tau) elementwise; tau [1, n + 1], beta [B, 1] -> [B, n + 1]
torch::Tensor distort_fractions(RiskMetric metric, const torch::Tensor& tau,
                                const torch::Tensor& beta) {
  switch (metric) {
    case RiskMetric::kNeutral:
      return tau.expand({beta.size(0), tau.size(1)});
    case RiskMetric::kWang: {
      // Phi(Phi^-1(tau) + beta); tau = 0 and 1 give -inf and +inf, whose CDF is exactly 0 and 1
      const auto z = std::sqrt(2.0) * torch::erfinv(2.0 * tau - 1.0) + beta;
      return 0.5 * torch::erfc(-z / std::sqrt(2.0));
    }
    case RiskMetric::kCvar:
      return torch::clamp_max(tau / beta, 1.0);
    case RiskMetric::kVar:
      return (tau >= beta).to(torch::kFloat64);
  }
  return tau;
}

}  // namespace

torch::Tensor distortion_weights(RiskMetric metric, const torch::Tensor& beta, int n) {
  const auto b = beta.to(torch::kFloat64).reshape({-1, 1});
  const auto tau = torch::arange(n + 1, torch::kFloat64).div_(n).unsqueeze(0);
  const auto g = distort_fractions(metric, tau, b);
  return g.slice(1, 1) - g.slice(1, 0, n);
}

torch::Tensor distorted_value(RiskMetric metric, const torch::Tensor& quantiles,
                              const torch::Tensor& beta) {
  if (metric == RiskMetric::kNeutral) return quantiles.mean(1);
  const int64_t n = quantiles.size(1);
  const auto sorted = std::get<0>(quantiles.sort(1));
  const auto weights = distortion_weights(metric, beta, static_cast<int>(n));
  return (weights.to(quantiles.scalar_type()) * sorted).sum(1);
}

}  // namespace dppo
