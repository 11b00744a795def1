#include "dppo/risk/distortion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dppo {

namespace {
constexpr double kMaxWangBeta = 100.0;
}  // namespace

const RiskMetricInfo& risk_metric_info(RiskMetric metric) {
  static const std::vector<RiskMetricInfo> table = {
      // Wang's (and the neutral observation's) beta within +-100: beyond about +-40 Wang's
      // weights are a single quantile's already, and a beta past float's range would be an
      // infinite observation
      {RiskMetric::kNeutral,
       {0.0, 0.0},
       {-kMaxWangBeta, kMaxWangBeta},
       0.0,
       {0.0},
       "neutral: beta has no effect on the value"},
      {RiskMetric::kWang,
       {-1.5, 1.5},
       {-kMaxWangBeta, kMaxWangBeta},
       0.0,
       {-1.5, -0.5, 0.0, 0.5, 1.5},
       "wang: beta > 0 = risk-averse, beta < 0 = risk-seeking, 0 = neutral"},
      {RiskMetric::kCvar,
       {0.05, 1.0},
       {1e-6, 1.0},
       1.0,
       {0.1, 0.5, 1.0},
       "cvar: beta in (0, 1], smaller = more risk-averse, 1 = neutral"},
      {RiskMetric::kVar,
       {0.05, 1.0},
       {1e-6, 1.0},
       0.5,
       {0.1, 0.5, 1.0},
       "var: beta in (0, 1] is the quantile level, smaller = more averse"},
      // eta below about 0.28 makes w_eta non-monotone (no inverse)
      {RiskMetric::kCpw,
       {0.5, 1.0},
       {0.3, 1.5},
       1.0,
       {0.5, 0.71, 1.0},
       "cpw: beta is IQN's eta (0.71 its default), 1 = neutral, beta < 1 weights the middle "
       "quantiles more and both tails less"},
      {RiskMetric::kPow,
       {-2.0, 2.0},
       {-50.0, 50.0},
       0.0,
       {-2.0, -1.0, 0.0, 1.0, 2.0},
       "pow: beta < 0 = risk-averse, beta > 0 = risk-seeking, 0 = neutral (IQN's eta)"},
  };
  for (const auto& row : table) {
    if (row.metric == metric) return row;
  }
  throw std::invalid_argument("risk metric without a row in the table");
}

void check_policy_beta(RiskMetric metric, BetaRange trained, double beta,
                       bool allow_extrapolation) {
  std::ostringstream m;
  m << "beta " << beta << ": ";
  const BetaRange valid = valid_range(metric);
  if (!std::isfinite(beta)) {
    m << "not a finite number";
  } else if (beta < valid.min || beta > valid.max) {
    m << "outside " << to_string(metric) << "'s valid range [" << valid.min << ", " << valid.max
      << "]";
  } else if (!allow_extrapolation && (beta < trained.min || beta > trained.max)) {
    m << "outside the range the policy was trained on [" << trained.min << ", " << trained.max
      << "] (--allow-extrapolation runs it anyway)";
  } else {
    return;
  }
  m << "; " << sign_convention(metric);
  throw std::invalid_argument(m.str());
}

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double normal_quantile(double p) {
  if (p <= 0.0) return -std::numeric_limits<double>::infinity();
  if (p >= 1.0) return std::numeric_limits<double>::infinity();
  // rational approximation (P. J. Acklam), relative error 1.15e-9
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  double x;
  if (p < kLow || p > 1.0 - kLow) {
    const double q = std::sqrt(-2.0 * std::log(p < kLow ? p : 1.0 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    if (p > kLow) x = -x;
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  // one Newton step on the exact CDF brings it to double precision
  const double e = normal_cdf(x) - p;
  const double density = std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI);
  return x - e / density;
}

double tversky_kahneman(double eta, double tau) {
  const double a = std::pow(tau, eta);
  return a / std::pow(a + std::pow(1.0 - tau, eta), 1.0 / eta);
}

namespace {

// w_eta^-1(u) by bisection: w is increasing for eta in the valid range, and 64 halvings of [0, 1]
// are below double's resolution
double inverse_tversky_kahneman(double eta, double u) {
  if (u <= 0.0 || u >= 1.0) return u;
  double low = 0.0, high = 1.0;
  for (int i = 0; i < 64; ++i) {
    const double mid = 0.5 * (low + high);
    (tversky_kahneman(eta, mid) < u ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

}  // namespace

double distort(RiskMetric metric, double beta, double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  switch (metric) {
    case RiskMetric::kNeutral:
      return tau;
    case RiskMetric::kWang:
      if (tau == 0.0 || tau == 1.0) return tau;
      return normal_cdf(normal_quantile(tau) + beta);
    case RiskMetric::kCvar:
      return std::min(tau / beta, 1.0);
    case RiskMetric::kVar:
      return tau >= beta ? 1.0 : 0.0;
    case RiskMetric::kCpw:
      return inverse_tversky_kahneman(beta, tau);
    case RiskMetric::kPow:
      return beta >= 0 ? std::pow(tau, 1.0 + beta) : 1.0 - std::pow(1.0 - tau, 1.0 - beta);
  }
  return tau;
}

std::vector<double> distortion_weights(RiskMetric metric, double beta, int n) {
  if (n <= 0) throw std::invalid_argument("distortion_weights: n must be positive");
  const BetaRange valid = valid_range(metric);
  if (metric != RiskMetric::kNeutral && !(beta >= valid.min && beta <= valid.max)) {
    throw std::invalid_argument("beta = " + std::to_string(beta) +
                                " is outside the valid range of " + sign_convention(metric));
  }
  std::vector<double> weights(n);
  // tau_k = k / n; VaR's step is placed at the first fraction that reaches beta
  double previous = 0.0;
  for (int k = 1; k <= n; ++k) {
    const double current = distort(metric, beta, static_cast<double>(k) / n);
    weights[k - 1] = current - previous;
    previous = current;
  }
  return weights;
}

double distorted_value(RiskMetric metric, double beta, std::vector<double> quantiles) {
  std::sort(quantiles.begin(), quantiles.end());
  const auto weights = distortion_weights(metric, beta, static_cast<int>(quantiles.size()));
  double value = 0.0;
  for (size_t k = 0; k < quantiles.size(); ++k) value += weights[k] * quantiles[k];
  return value;
}

}  // namespace dppo
