#include "dppo/algo/returns.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "dppo/algo/sr_lambda.h"

namespace dppo {
namespace {

torch::Tensor column(std::vector<float> v) {
  return torch::tensor(v).reshape({static_cast<int64_t>(v.size()), 1});
}

// Three steps of one env: step 1 times out (final observation valued 7), step 2 terminates.
struct ThreeSteps {
  torch::Tensor rewards = column({1, 2, 3});
  torch::Tensor values = column({0.5, 1.0, 1.5});
  torch::Tensor last = torch::tensor({2.0f});  // [E]
  torch::Tensor at_timeout = column({0, 7, 0});
  torch::Tensor timed_out = column({0, 1, 0});
  torch::Tensor terminated = column({0, 0, 1});
  torch::Tensor done = column({0, 1, 1});
};

TEST(Returns, SuccessorUsesNextRowFinalObservationAndLast) {
  ThreeSteps s;
  const auto next = successor(s.values.unsqueeze(-1), s.last.unsqueeze(-1),
                              s.at_timeout.unsqueeze(-1), s.timed_out);
  EXPECT_TRUE(torch::allclose(next.squeeze(-1), column({1.0, 7.0, 2.0})));
}

TEST(Returns, GaeHandComputedWithTerminationAndTimeout) {
  ThreeSteps s;
  const auto next = successor(s.values, s.last, s.at_timeout, s.timed_out);
  const auto a = generalized_advantages(s.rewards, s.values, next, s.terminated, s.done, 0.9, 0.8);
  // delta = [1 + 0.9 - 0.5, 2 + 0.9 * 7 - 1, 3 - 1.5]; the timeout cuts the recursion
  EXPECT_NEAR(a[2][0].item<float>(), 1.5, 1e-6);
  EXPECT_NEAR(a[1][0].item<float>(), 7.3, 1e-5);
  EXPECT_NEAR(a[0][0].item<float>(), 1.4 + 0.72 * 7.3, 1e-5);
}

TEST(Returns, GaeWithLambdaOneIsDiscountedReturnMinusValue) {
  const auto rewards = torch::rand({5, 3});
  const auto values = torch::rand({5, 3});
  const auto next = torch::cat({values.slice(0, 1), torch::full({1, 3}, 0.7f)});
  const auto zeros = torch::zeros({5, 3});
  const auto a = generalized_advantages(rewards, values, next, zeros, zeros, 0.95, 1.0);
  auto ret = torch::full({3}, 0.7f);
  for (int t = 4; t >= 0; --t) {
    ret = rewards[t] + 0.95 * ret;
    EXPECT_TRUE(torch::allclose(a[t], ret - values[t], 1e-5, 1e-5)) << t;
  }
}

struct SrCase {
  int64_t steps = 4, envs = 2, samples = 6;
  torch::Tensor rewards = torch::randn({steps, envs});
  torch::Tensor theta = torch::randn({steps, envs, samples});
  torch::Tensor last = torch::randn({envs, samples});
  torch::Tensor at_timeout = torch::randn({steps, envs, samples});
  torch::Tensor terminated = torch::zeros({steps, envs});
  torch::Tensor timed_out = torch::zeros({steps, envs});
  SrCase() {
    terminated[1][0] = 1;  // env 0 ends in a terminal state at step 1
    timed_out[2][1] = 1;   // env 1 times out at step 2
  }
  torch::Tensor next() const { return successor(theta, last, at_timeout, timed_out); }
  torch::Tensor done() const { return terminated + timed_out; }
  torch::Tensor targets(double lambda, torch::Generator& g) const {
    return sr_lambda_targets(rewards, theta, next(), terminated, done(), 0.9, lambda, g);
  }
};

TEST(SrLambda, LambdaZeroIsOneStepTarget) {
  SrCase c;
  auto g = at::detail::createCPUGenerator(3);
  const auto expected = c.rewards.unsqueeze(-1) + 0.9 * (1 - c.terminated).unsqueeze(-1) * c.next();
  EXPECT_TRUE(torch::allclose(c.targets(0.0, g), expected, 1e-5, 1e-6));
}

TEST(SrLambda, LambdaOneIsNStepReturnToRolloutOrEpisodeEnd) {
  SrCase c;
  auto g = at::detail::createCPUGenerator(3);
  const auto z = c.targets(1.0, g);
  const auto r = c.rewards;
  // env 0: terminal at step 1; steps 2, 3 run to the rollout end and bootstrap on `last`
  const auto e0_3 = r[3][0] + 0.9 * c.last[0];
  EXPECT_TRUE(torch::allclose(z[3][0], e0_3, 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(z[2][0], r[2][0] + 0.9 * e0_3, 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(z[1][0], r[1][0].expand({c.samples}), 1e-6, 1e-6));
  EXPECT_TRUE(torch::allclose(z[0][0], r[0][0] + 0.9 * r[1][0], 1e-5, 1e-6));
  // env 1: timeout at step 2 bootstraps on the final observation's samples
  const auto e1_2 = r[2][1] + 0.9 * c.at_timeout[2][1];
  EXPECT_TRUE(torch::allclose(z[2][1], e1_2, 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(z[0][1], r[0][1] + 0.9 * (r[1][1] + 0.9 * e1_2), 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(z[3][1], r[3][1] + 0.9 * c.last[1], 1e-5, 1e-6));
}

TEST(SrLambda, IntermediateLambdaKeepsThatFractionOfCarriedSamples) {
  // gamma = 1, no rewards: target_0 holds `last` samples with probability lambda and the critic's
  // own samples at step 1 otherwise
  const int64_t m = 20000;
  const auto zeros = torch::zeros({2, 1});
  const auto theta = torch::cat({torch::full({1, 1, m}, -1.0f), torch::full({1, 1, m}, 5.0f)});
  const auto next = torch::cat({theta.slice(0, 1), torch::full({1, 1, m}, 9.0f)});
  auto g = at::detail::createCPUGenerator(11);
  const auto z = sr_lambda_targets(zeros, theta, next, zeros, zeros, 1.0, 0.3, g);
  EXPECT_TRUE(torch::all(z[1] == 9.0f).item<bool>());
  const double kept = (z[0] == 9.0f).to(torch::kFloat).mean().item<double>();
  const double replaced = (z[0] == 5.0f).to(torch::kFloat).mean().item<double>();
  EXPECT_NEAR(kept, 0.3, 0.015);
  EXPECT_NEAR(kept + replaced, 1.0, 1e-9);
}

}  // namespace
}  // namespace dppo
