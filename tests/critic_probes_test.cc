// The critic probes of step-up and course trials: realised returns in closed form, the fall
// ending the return, the bootstrap spread over the last state's quantiles, and calibration.
#include "dppo/eval/quadruped/critic_probes.h"

#include <gtest/gtest.h>

namespace dppo {
namespace {

TEST(CriticProbesTest, RealisedReturnsDiscountFromTheReadingAndBootstrapEachEndQuantile) {
  ProbeTrace trace;
  trace.add_reward(5.0);  // before the reading: not part of its return
  trace.add_reading("edge", {3.0, 1.0});
  trace.add_reward(1.0);
  trace.add_reward(2.0);
  trace.finish(0.5, {4.0, 8.0});
  const auto& r = trace.readings().at(0);
  EXPECT_EQ(r.step, 1);
  EXPECT_EQ(r.quantiles, (std::vector<double>{1.0, 3.0}));  // sorted
  // 1 + 0.5 * 2 = 2, then 0.25 times each end quantile
  EXPECT_EQ(r.realised, (std::vector<double>{3.0, 4.0}));
}

TEST(CriticProbesTest, AFallEndsTheReturnWithoutABootstrap) {
  ProbeTrace trace;
  trace.add_reading("edge", {0.0});
  trace.add_reward(1.0);
  trace.add_reward(1.0);
  trace.finish(0.9, {});
  EXPECT_EQ(trace.readings().at(0).realised, (std::vector<double>{1.9}));
}

TEST(CriticProbesTest, CalibrationCountsEachTrialOnceAndSeesAMissingFallMode) {
  // four trials predicting quantiles {1, 2, 3, 4} (levels 1/8, 3/8, 5/8, 7/8); three realise 2.5,
  // one falls at once and realises 0: a critic without the fall mode
  std::vector<ProbeTrace> traces(4);
  for (int k = 0; k < 4; ++k) {
    traces[k].add_reading("edge", {1, 2, 3, 4});
    traces[k].add_reward(k == 0 ? 0.0 : 2.5);
    traces[k].finish(0.99, k == 0 ? std::vector<double>{} : std::vector<double>{0.0, 0.0});
  }
  std::vector<const ProbeTrace*> all;
  for (const auto& t : traces) all.push_back(&t);
  const auto c = calibrate_probes(all);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].name, "edge");
  EXPECT_EQ(c[0].trials, 4);
  EXPECT_EQ(c[0].observed, (std::vector<double>{0.25, 0.25, 1.0, 1.0}));
  EXPECT_DOUBLE_EQ(c[0].error, (0.125 + 0.125 + 0.375 + 0.125) / 4);
  EXPECT_DOUBLE_EQ(c[0].mean_predicted, 2.5);
  EXPECT_DOUBLE_EQ(c[0].mean_realised, 0.75 * 2.5);
  EXPECT_EQ(c[0].realised_p05, 0.0);
}

}  // namespace
}  // namespace dppo
