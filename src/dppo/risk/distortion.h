// Distortion risk metrics over the N quantiles of a value distribution.
//
// A metric is a distortion g_beta: [0, 1] -> [0, 1] of the quantile fractions; the risk value of
// N sorted quantiles theta_(1) <= ... <= theta_(N) is sum_k (g(k / N) - g((k - 1) / N)) theta_(k).
// Pure math, no LibTorch: see distortion_tensor.h for the batched version. Everything a metric
// is besides its formula (name, ranges, neutral beta, the betas a sweep reports, the sign
// convention shown to users) is one row of one table (distortion.cc).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "dppo/util/enum_names.h"

namespace dppo {

enum class RiskMetric {
  kNeutral,  // g(tau) = tau: the mean; beta is ignored
  kWang,     // g(tau) = Phi(Phi^-1(tau) + beta); beta > 0 averse, beta < 0 seeking, 0 neutral
  kCvar,     // g(tau) = min(tau / beta, 1); beta in (0, 1], 1 neutral, small beta averse
  kVar,      // g(tau) = 1{tau >= beta}: the beta-quantile (value at risk); beta in (0, 1]
  // Dabney et al. 2018 (IQN) distort the fraction a quantile is read at, Z(b(tau)) for uniform
  // tau; as a distortion of the CDF that is g = b^-1, so that the value is IQN's E Z(b(tau)).
  kCpw,  // b = Tversky-Kahneman's w_eta(tau) = tau^eta / (tau^eta + (1 - tau)^eta)^(1 / eta),
         // beta = eta in [0.3, 1.5], 1 neutral; g = w^-1 has no closed form (bisection)
  kPow,  // b = tau^(1 / (1 + beta)) for beta >= 0, 1 - (1 - tau)^(1 / (1 - beta)) below:
         // g = tau^(1 + beta) (seeking), 1 - (1 - tau)^(1 - beta) (beta < 0 averse)
};

inline constexpr EnumNames<RiskMetric, 6> kRiskMetricNames{{{{RiskMetric::kNeutral, "neutral"},
                                                             {RiskMetric::kWang, "wang"},
                                                             {RiskMetric::kCvar, "cvar"},
                                                             {RiskMetric::kVar, "var"},
                                                             {RiskMetric::kCpw, "cpw"},
                                                             {RiskMetric::kPow, "pow"}}}};

struct BetaRange {
  double min;
  double max;
};

struct RiskMetricInfo {
  RiskMetric metric;
  BetaRange training;               // the range the paper trains on (Wang [-1.5, 1.5], CVaR (0, 1])
  BetaRange valid;                  // the range beta may take at all
  double neutral;                   // the beta at which the metric is the mean (VaR: the median)
  std::vector<double> sweep_betas;  // what an evaluation reports by default
  std::string sign_convention;      // one line for users
};
const RiskMetricInfo& risk_metric_info(RiskMetric metric);

// Throws std::invalid_argument naming the accepted names.
inline RiskMetric parse_risk_metric(std::string_view name) { return kRiskMetricNames.parse(name); }
inline std::string to_string(RiskMetric metric) {
  return std::string(kRiskMetricNames.name(metric));
}
inline BetaRange default_training_range(RiskMetric m) { return risk_metric_info(m).training; }
inline BetaRange valid_range(RiskMetric m) { return risk_metric_info(m).valid; }
inline double neutral_beta(RiskMetric m) { return risk_metric_info(m).neutral; }
inline std::string sign_convention(RiskMetric m) { return risk_metric_info(m).sign_convention; }

// Checks a beta a policy trained on `trained` is asked to run at: not finite, or outside the
// metric's valid range, is an error; outside `trained`, too, unless extrapolation is allowed (the
// paper: such betas give "stable but more risk-averse or affine behavior"). Throws
// std::invalid_argument naming the beta, the range and the sign convention.
void check_policy_beta(RiskMetric metric, BetaRange trained, double beta, bool allow_extrapolation);

// Tversky and Kahneman's probability weighting w_eta(tau), the fraction CPW reads a quantile at.
double tversky_kahneman(double eta, double tau);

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
