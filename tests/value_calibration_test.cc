// The critic's calibration on training's own episodes (algo/value_calibration.h): closed-form
// cases of the measure, then the tracker's bookkeeping of returns, falls, time-outs and resumes.
#include "dppo/algo/value_calibration.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace dppo {
namespace {

double level(int i, int n) { return (i + 0.5) / n; }

TEST(ValueCalibration, AnExactCriticOfATwoPointReturnIsCalibrated) {
  // returns -10 (a fall) with probability 0.1, else +5; the exact 20-quantile critic has 2 atoms
  // at -10: ties are where an indicator count would fail and the randomised PIT does not
  const int n = 20;
  std::vector<float> q(n, 5.0f);
  q[0] = q[1] = -10.0f;
  CalibrationSums sums(n);
  for (int k = 0; k < 1000; ++k) {
    const bool fall = k % 10 == 0;
    sums.add(q, {fall ? -10.0 : 5.0}, fall);
  }
  EXPECT_NEAR(sums.error(), 0.0, 1e-12);
  EXPECT_NEAR(sums.below_q05 / sums.samples, 0.05, 1e-12);
  EXPECT_NEAR(sums.below_q01 / sums.samples, 0.01, 1e-12);
  // every fall is in the predicted 10% tail: half of them below its 5% quantile
  EXPECT_NEAR(sums.terminal_below_q05 / sums.terminal_samples, 0.5, 1e-12);
  EXPECT_NEAR(sums.terminal_below_q01 / sums.terminal_samples, 0.1, 1e-12);
  // a critic blind to the fall (all atoms at the mean 3.5) puts every fall below every quantile
  CalibrationSums blind(n);
  for (int k = 0; k < 1000; ++k) {
    blind.add(std::vector<float>(n, 3.5f), {k % 10 ? 5.0 : -10.0}, k % 10 == 0);
  }
  EXPECT_NEAR(blind.below_q05 / blind.samples, 0.1, 1e-12);
  EXPECT_NEAR(blind.terminal_below_q05 / blind.terminal_samples, 1.0, 1e-12);
  // the observed share is 0.1 at every level: the error is the mean of |0.1 - tau|
  double expected = 0;
  for (int i = 0; i < n; ++i) expected += std::abs(0.1 - level(i, n)) / n;
  EXPECT_NEAR(blind.error(), expected, 1e-12);
}

TEST(ValueCalibration, AShiftedCriticHasTheClosedFormError) {
  // returns on a uniform grid over (0, 1); the exact critic's quantiles are its levels
  const int n = 20, m = 1000;
  for (const double shift : {0.0, 0.1, -0.25}) {
    std::vector<float> q(n);
    for (int i = 0; i < n; ++i) q[i] = static_cast<float>(level(i, n) + shift);
    CalibrationSums sums(n);
    for (int k = 0; k < m; ++k) sums.add(q, {(k + 0.5) / m}, false);
    // P(g < tau + s) = clamp(tau + s, 0, 1) on the grid, so the error is mean |clamp - tau|
    double expected = 0;
    for (int i = 0; i < n; ++i) {
      expected += std::abs(std::clamp(level(i, n) + shift, 0.0, 1.0) - level(i, n)) / n;
    }
    EXPECT_NEAR(sums.error(), expected, 2e-6) << shift;  // float quantiles
  }
}

TEST(ValueCalibration, SharesBetweenTiesAreLinear) {
  const std::vector<float> q = {0, 1, 1, 1, 2};
  EXPECT_DOUBLE_EQ(share_below(q, 1.0, 0.2), 0.0);  // F(1-) = 0.2
  EXPECT_DOUBLE_EQ(share_below(q, 1.0, 0.5), 0.5);  // halfway to F(1) = 0.8
  EXPECT_DOUBLE_EQ(share_below(q, 1.0, 0.8), 1.0);
  EXPECT_DOUBLE_EQ(share_below(q, 1.5, 0.79), 0.0);  // no atom at 1.5: an indicator
  EXPECT_DOUBLE_EQ(share_below(q, 1.5, 0.81), 1.0);
}

// Two envs stepped by hand: rewards 1, gamma 0.5, every state sampled.
struct Steps {
  TrainingCalibration tracker{2, 4, 0.5, {1, 10}};
  void step(float v0, float v1, bool end0, bool timeout0, float tail = 0) {
    const auto values = torch::tensor({{v0, v0, v0, v0}, {v1, v1, v1, v1}});
    const auto at_timeout = torch::full({2, 4}, tail);
    const auto fell = torch::tensor({end0 && !timeout0 ? 1.f : 0.f, 0.f});
    const auto timed_out = torch::tensor({timeout0 ? 1.f : 0.f, 0.f});
    tracker.observe_step(values, torch::ones({2}), fell, timed_out, at_timeout);
  }
};

double stat(const TrainingCalibration& t, const std::string& name) {
  for (const auto& [k, v] : t.stats()) {
    if (k == name) return v;
  }
  return std::nan("");
}

TEST(ValueCalibration, FallsEndTheReturnAndTimeOutsBootstrapFromTheCritic) {
  // env 0 falls after three steps: the returns from its states are 1.75, 1.5 and 1; a critic
  // predicting them exactly (all atoms on the return: a tie) is calibrated
  Steps fall;
  fall.step(1.75f, 0, false, false);
  fall.step(1.5f, 0, false, false);
  fall.step(1.0f, 0, true, false);
  fall.tracker.end_iteration();
  EXPECT_EQ(stat(fall.tracker, "critic/resolved"), 3);  // env 1 never ended
  EXPECT_EQ(stat(fall.tracker, "critic/terminal_resolved"), 3);
  EXPECT_NEAR(stat(fall.tracker, "critic/calibration_error"), 0, 1e-12);
  EXPECT_NEAR(stat(fall.tracker, "critic/below_q05"), 0.05, 1e-12);

  // a time-out after two steps bootstraps 0.25 x 8 from the first state, 0.5 x 8 from the second
  Steps timeout;
  timeout.step(1.5f + 2.0f, 0, false, false);
  timeout.step(1.0f + 4.0f, 0, true, true, 8.0f);
  timeout.tracker.end_iteration();
  EXPECT_EQ(stat(timeout.tracker, "critic/resolved"), 2);
  EXPECT_EQ(stat(timeout.tracker, "critic/terminal_resolved"), 0);
  EXPECT_NEAR(stat(timeout.tracker, "critic/calibration_error"), 0, 1e-12);
  EXPECT_TRUE(std::isnan(stat(timeout.tracker, "critic/terminal_below_q05")));
  // a critic that ignored the bootstrap predicts too little: every return above every quantile
  Steps blind;
  blind.step(1.5f, 0, false, false);
  blind.step(1.0f, 0, true, true, 8.0f);
  blind.tracker.end_iteration();
  EXPECT_NEAR(stat(blind.tracker, "critic/below_q05"), 0, 1e-12);
  EXPECT_NEAR(stat(blind.tracker, "critic/calibration_error"), 0.5, 1e-12);  // mean of 1 - tau
}

TEST(ValueCalibration, TheWindowKeepsTheLastIterationsAndSurvivesAResume) {
  Steps s;
  s.tracker = TrainingCalibration(2, 4, 0.5, {1, 2});
  for (int iteration = 0; iteration < 3; ++iteration) {
    s.step(1.0f, 0, true, false);  // one resolved state per iteration
    s.tracker.end_iteration();
  }
  EXPECT_EQ(stat(s.tracker, "critic/resolved"), 2);  // a window of two iterations
  torch::serialize::OutputArchive out;
  s.tracker.save(out);
  std::ostringstream bytes;
  out.save_to(bytes);
  torch::serialize::InputArchive in;
  std::istringstream read(bytes.str());
  in.load_from(read);
  TrainingCalibration resumed(2, 4, 0.5, {1, 2});
  resumed.load(in);
  for (const auto& [name, value] : s.tracker.stats()) {
    if (name == "critic/seconds") continue;  // the time of an iteration, not of the window
    if (std::isnan(value)) {
      EXPECT_TRUE(std::isnan(stat(resumed, name))) << name;
    } else {
      EXPECT_DOUBLE_EQ(stat(resumed, name), value) << name;
    }
  }
  // a critic of another size starts a new window
  TrainingCalibration other(2, 8, 0.5, {1, 2});
  other.load(in);
  EXPECT_EQ(stat(other, "critic/resolved"), 0);
}

TEST(ValueCalibration, OffMeansNoMetrics) {
  TrainingCalibration off(2, 4, 0.5, {0, 10});
  off.observe_step(torch::zeros({2, 4}), torch::ones({2}), torch::ones({2}), torch::zeros({2}),
                   torch::zeros({2, 4}));
  off.end_iteration();
  EXPECT_TRUE(off.stats().empty());
}

}  // namespace
}  // namespace dppo
