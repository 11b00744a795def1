// Calibration of the critic: counts against closed forms (a known return distribution), and a
// real policy through calibrate().
#include "dppo/eval/calibration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "dppo/risk/distortion.h"
#include "dppo/util/json.h"
#include "support/test_policies.h"

namespace dppo {
namespace {

TEST(Calibration, CountsReturnsAtOrBelowEachSortedQuantile) {
  CalibrationCounts counts(3);
  counts.add({3.0f, 1.0f, 2.0f}, 1.5);  // sorted 1, 2, 3: below the second and third
  counts.add({1.0f, 2.0f, 3.0f}, 1.0);  // at the first counts as below
  EXPECT_EQ(counts.samples(), 2);
  EXPECT_EQ(counts.observed(), (std::vector<double>{0.5, 1.0, 1.0}));
  EXPECT_EQ(counts.levels(), (std::vector<double>{1.0 / 6, 0.5, 5.0 / 6}));
  EXPECT_NEAR(counts.error(), (std::abs(0.5 - 1.0 / 6) + 0.5 + 1.0 / 6) / 3, 1e-12);
}

// Returns drawn from N(0, 1); a critic predicting its quantiles shifted by `shift`.
CalibrationCounts normal_returns(double shift, int n_quantiles, int samples) {
  CalibrationCounts counts(n_quantiles);
  std::vector<float> q(n_quantiles);
  for (int i = 0; i < n_quantiles; ++i) {
    q[i] = static_cast<float>(normal_quantile((i + 0.5) / n_quantiles) + shift);
  }
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  for (int s = 0; s < samples; ++s) counts.add(q, normal(rng));
  return counts;
}

TEST(Calibration, ACriticPredictingTheTrueQuantilesIsCalibrated) {
  const auto counts = normal_returns(0.0, 20, 40000);
  const auto tau = counts.levels(), seen = counts.observed();
  for (size_t i = 0; i < tau.size(); ++i) EXPECT_NEAR(seen[i], tau[i], 0.01) << tau[i];
  EXPECT_LT(counts.error(), 0.006);
}

TEST(Calibration, AnOptimisticCriticIsOffByTheClosedForm) {
  // quantiles one standard deviation too high: P(G <= q_tau) = Phi(Phi^-1(tau) + 1)
  const auto counts = normal_returns(1.0, 20, 40000);
  const auto tau = counts.levels(), seen = counts.observed();
  double expected_error = 0;
  for (size_t i = 0; i < tau.size(); ++i) {
    const double expected = normal_cdf(normal_quantile(tau[i]) + 1.0);
    EXPECT_NEAR(seen[i], expected, 0.01) << tau[i];
    expected_error += std::abs(expected - tau[i]) / tau.size();
  }
  EXPECT_NEAR(counts.error(), expected_error, 0.005);
  EXPECT_GT(counts.error(), 0.2);
}

// A critic blind to beta predicts the mixture over the betas: returns N(-1, 1) at one beta and
// N(+1, 1) at the other, the critic the mixture's quantiles at both. Read per beta it is off by
// far; pooled over the two betas it is calibrated.
TEST(Calibration, ABetaBlindCriticIsCalibratedPooledOverBeta) {
  std::mt19937 rng(3);
  std::normal_distribution<double> unit(0.0, 1.0);
  const int n = 20, samples = 20000;
  std::vector<double> mixture(200000);
  for (size_t k = 0; k < mixture.size(); ++k) mixture[k] = unit(rng) + (k % 2 ? 1.0 : -1.0);
  std::sort(mixture.begin(), mixture.end());
  std::vector<float> q(n);
  for (int i = 0; i < n; ++i) q[i] = static_cast<float>(mixture[(i + 0.5) / n * mixture.size()]);
  std::vector<CalibrationResult> results;
  for (const double mean : {-1.0, 1.0}) {
    CalibrationResult r{mean, CalibrationCounts(n), {}};
    for (int k = 0; k < samples; ++k) r.counts.add(q, unit(rng) + mean);
    EXPECT_GT(r.counts.error(), 0.1) << mean;
    results.push_back(r);
  }
  const CalibrationCounts pooled = pooled_counts(results);
  EXPECT_EQ(pooled.samples(), 2 * samples);
  EXPECT_LT(pooled.error(), 0.01);
  EXPECT_NE(format_calibration(results).find("pooled"), std::string::npos);
}

TEST(Calibration, RunsARealPolicyAndReportsItsDistributions) {
  auto loaded = load_policy(testing::bridge_checkpoint());
  CalibrationOptions options;
  options.betas = {-1.0, 1.0};
  options.episodes = 16;
  options.snapshot_steps = {0, 3};
  const auto results = calibrate(loaded, options);
  ASSERT_EQ(results.size(), 2u);
  for (const auto& r : results) {
    EXPECT_GE(r.counts.samples(), 16);  // every state of every episode
    ASSERT_EQ(r.snapshots.size(), 2u);
    const auto& s = r.snapshots[0];
    EXPECT_EQ(s.quantiles.size(), 8u);
    EXPECT_TRUE(std::is_sorted(s.quantiles.begin(), s.quantiles.end()));
    EXPECT_DOUBLE_EQ(s.distorted, distorted_value(RiskMetric::kWang, r.beta, s.quantiles));
  }
  // seeking (beta < 0) weighs the upper quantiles: its risk value is the larger
  EXPECT_GT(results[0].snapshots[0].distorted, results[1].snapshots[0].distorted);
  const Json json = Json::parse(calibration_json(loaded, results));
  EXPECT_EQ(json["rows"].size(), 2u * 8u);
  EXPECT_EQ(json["distributions"].size(), 4u);
}

}  // namespace
}  // namespace dppo
