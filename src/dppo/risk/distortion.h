// Distortion risk metrics over the N quantiles of a value distribution.
//
// A metric is a distortion g_beta: [0, 1] -> [0, 1] of the quantile fractions; the risk value of
// N sorted quantiles theta_(1) <= ... <= theta_(N) is sum_k (g(k / N) - g((k - 1) / N)) theta_(k).
// Pure math, no LibTorch: see distortion_tensor.h for the batched version.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace dppo {

enum class RiskMetric {
  kNeutral,  // g(tau) = tau: the mean; beta is ignored
  kWang,     // g(tau) = Phi(Phi^-1(tau) + beta); beta > 0 averse, beta < 0 seeking, 0 neutral
  kCvar,     // g(tau) = min(tau / beta, 1); beta in (0, 1], 1 neutral, small beta averse
  kVar,      // g(tau) = 1{tau >= beta}: the beta-quantile (value at risk); beta in (0, 1]
};

struct BetaRange {
  double min;
  double max;
};

// "neutral", "wang", "cvar", "var"; throws std::invalid_argument naming the accepted names.
RiskMetric parse_risk_metric(std::string_view name);
std::string to_string(RiskMetric metric);

// The range the paper trains on (Wang [-1.5, 1.5], CVaR (0, 1]) and the range beta may take at all.
BetaRange default_training_range(RiskMetric metric);
BetaRange valid_range(RiskMetric metric);
// The beta at which the metric equals the mean (VaR has none: the median is returned).
double neutral_beta(RiskMetric metric);
// One line for users: which direction of beta is averse.
std::string sign_convention(RiskMetric metric);

// g_beta(tau) for tau in [0, 1].
double distort(RiskMetric metric, double beta, double tau);

// Weights of the n sorted quantiles (ascending); non-negative, summing to 1.
std::vector<double> distortion_weights(RiskMetric metric, double beta, int n);

// Risk value of n quantiles in any order (they are sorted here).
double distorted_value(RiskMetric metric, double beta, std::vector<double> quantiles);

// Standard normal CDF and its inverse (inverse: Acklam's rational approximation + one Newton step).
double normal_cdf(double x);
double normal_quantile(double p);

}  // namespace dppo
