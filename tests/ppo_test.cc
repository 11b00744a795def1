// PPO / DPPO as the runner drives it: the act / record / update cycle, the targets of a
// hand-computed rollout, and what one optimisation step does.
#include "dppo/algo/ppo.h"

#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "dppo/config/train_config.h"

namespace dppo {
namespace {

torch::Tensor column(std::vector<float> v) {
  return torch::tensor(v).reshape({static_cast<int64_t>(v.size()), 1});
}

struct TinyPpo {
  explicit TinyPpo(CriticKind kind, int quantiles = 1, int64_t envs = 1, int64_t steps = 3) {
    config.critic.kind = kind;
    config.critic.num_quantiles = quantiles;
    config.ppo.normalize_advantages = false;
    config.ppo.gamma = 0.9;
    config.ppo.lambda = 0.8;
    config.policy.actor_hidden = config.policy.critic_hidden = {8};
    config.policy.normalize_observations = false;
    torch::manual_seed(0);
    shape = {3, 2, 2, config.critic.outputs()};
    policy = ActorCritic(shape, config.policy);
    ppo = std::make_unique<Ppo>(policy, config.ppo, config.critic, config.risk.metric, envs, steps,
                                1);
  }
  TrainConfig config;
  PolicyShape shape;
  ActorCritic policy{nullptr};
  std::unique_ptr<Ppo> ppo;
};

// Three steps of one env: step 1 times out (final observation valued 7), step 2 terminates.
Rollout three_steps(const PolicyShape& shape, const torch::Tensor& values,
                    const torch::Tensor& at_timeout, const torch::Tensor& last) {
  Rollout r(3, 1, shape);
  r.rewards = column({1, 2, 3});
  r.values = values;
  r.at_timeout = at_timeout;
  r.last_values = last;
  r.timed_out = column({0, 1, 0});
  r.terminated = column({0, 0, 1});
  return r;
}

// The stochastic evaluation draws actions around the mean with the actor's std: over many draws
// their mean is the deterministic action and their spread the std.
TEST(ActorCritic, SampledActionsAreTheGaussianAroundTheMean) {
  TinyPpo tiny(CriticKind::kExpected);
  const auto obs = torch::randn({1, 3}).expand({20000, 3});
  auto generator = at::make_generator<at::CPUGeneratorImpl>(5);
  torch::NoGradGuard no_grad;
  const auto drawn = tiny.policy->sampled_action(obs, generator);
  const auto mean = tiny.policy->deterministic_action(obs.slice(0, 0, 1));
  const auto std = tiny.policy->actor->std();
  EXPECT_TRUE(torch::allclose(drawn.mean(0), mean[0], 0, 0.03)) << drawn.mean(0) << mean[0];
  EXPECT_TRUE(torch::allclose(drawn.std(0), std, 0.03)) << drawn.std(0) << std;
}

TEST(Ppo, ExpectedCriticTargetsAreGaeOfTheValuesPlusTheValues) {
  TinyPpo s(CriticKind::kExpected);
  Rollout r = three_steps(s.shape, column({0.5, 1.0, 1.5}).unsqueeze(-1),
                          column({0, 7, 0}).unsqueeze(-1), torch::tensor({{2.0f}}));
  auto generator = at::make_generator<at::CPUGeneratorImpl>(3);
  s.ppo->compute_targets(r, generator);
  // delta = [1 + 0.9 - 0.5, 2 + 0.9 * 7 - 1, 3 - 1.5]; the timeout cuts the recursion
  const std::vector<double> expected = {1.4 + 0.72 * 7.3, 7.3, 1.5};
  for (int t = 0; t < 3; ++t) {
    EXPECT_NEAR(r.advantages[t][0].item<double>(), expected[t], 1e-5) << t;
    EXPECT_NEAR(r.value_targets[t][0][0].item<double>(),
                expected[t] + r.values[t][0][0].item<double>(), 1e-5);
  }
}

TEST(Ppo, DistributionalGaeRunsOnTheDistortedValueOfEachSamplesBeta) {
  TinyPpo s(CriticKind::kQuantile, 4);
  const auto values = torch::tensor({{{3.f, 0.f, 2.f, 1.f}},
                                     {{1.f, 5.f, 2.f, 0.f}},
                                     {{4.f, 4.f, 1.f, 3.f}}});  // [3, 1, 4], any order
  const auto at_timeout =
      torch::zeros({3, 1, 4}).index_put_({1, 0}, torch::tensor({7.f, 6.f, 9.f, 8.f}));
  Rollout r = three_steps(s.shape, values, at_timeout, torch::tensor({{2.f, 2.f, 2.f, 2.f}}));
  r.beta = column({1.0, -0.5, 0.0});
  auto generator = at::make_generator<at::CPUGeneratorImpl>(3);
  s.ppo->compute_targets(r, generator);
  auto v = [&](double beta, std::vector<double> q) {
    return distorted_value(RiskMetric::kWang, beta, q);
  };
  // each step's value and successor value under that step's beta
  const double d2 = 3 - v(0.0, {4, 4, 1, 3});
  const double d1 = 2 + 0.9 * v(-0.5, {7, 6, 9, 8}) - v(-0.5, {1, 5, 2, 0});
  const double d0 = 1 + 0.9 * v(1.0, {1, 5, 2, 0}) - v(1.0, {3, 0, 2, 1});
  EXPECT_NEAR(r.advantages[2][0].item<double>(), d2, 1e-5);
  EXPECT_NEAR(r.advantages[1][0].item<double>(), d1, 1e-5);
  EXPECT_NEAR(r.advantages[0][0].item<double>(), d0 + 0.72 * d1, 1e-5);
  // SR(1) targets: the terminal step's samples are its reward; the timeout bootstraps from the
  // final observation's samples
  EXPECT_TRUE(torch::allclose(r.value_targets[2][0], torch::full({4}, 3.f)));
  EXPECT_TRUE(torch::allclose(std::get<0>(r.value_targets[1][0].sort()),
                              2 + 0.9f * torch::tensor({6.f, 7.f, 8.f, 9.f})));
}

// With ppo.terminal_premium a terminal step bootstraps its own premium V_beta(s) - E Z(s): the
// advantage there is r - E Z(s) + (gamma - 1) * premium instead of r - V_beta(s); the other
// steps and the critic's targets are unchanged.
TEST(Ppo, TerminalPremiumChargesAnEndAtTheExpectedValue) {
  const auto values = torch::tensor({{{3.f, 0.f, 2.f, 1.f}},
                                     {{1.f, 5.f, 2.f, 0.f}},
                                     {{4.f, 0.f, 1.f, 3.f}}});  // terminal row: mean 2
  auto rollout_of = [&](TinyPpo& s) {
    Rollout r = three_steps(s.shape, values, torch::zeros({3, 1, 4}),
                            torch::tensor({{2.f, 2.f, 2.f, 2.f}}));
    r.beta = column({1.0, -0.5, 1.5});
    auto generator = at::make_generator<at::CPUGeneratorImpl>(3);
    s.ppo->compute_targets(r, generator);
    return r;
  };
  TinyPpo paper(CriticKind::kQuantile, 4), premium(CriticKind::kQuantile, 4);
  premium.config.ppo.terminal_premium = true;
  premium.ppo = std::make_unique<Ppo>(premium.policy, premium.config.ppo, premium.config.critic,
                                      premium.config.risk.metric, 1, 3, 1);
  const Rollout a = rollout_of(paper), b = rollout_of(premium);
  const double v = distorted_value(RiskMetric::kWang, 1.5, {4, 0, 1, 3});
  ASSERT_LT(v, 2.0 - 0.5) << "averse: well below the mean";
  EXPECT_NEAR(a.advantages[2][0].item<double>(), 3 - v, 1e-5);
  EXPECT_NEAR(b.advantages[2][0].item<double>(), 3 - 2.0 + (0.9 - 1) * (v - 2.0), 1e-5);
  // step 1 timed out (the recursion is cut there): its advantage and everything's targets agree
  for (int t : {0, 1}) {
    EXPECT_NEAR(a.advantages[t][0].item<double>(), b.advantages[t][0].item<double>(), 1e-6) << t;
  }
  EXPECT_TRUE(torch::equal(a.value_targets, b.value_targets));
}

TEST(Ppo, UpdateNeedsAFullRolloutAndReportsItsStats) {
  TinyPpo s(CriticKind::kQuantile, 5, 2, 2);
  const auto obs = torch::randn({2, 3});
  const EnvStep step{torch::ones({2}), torch::zeros({2}), torch::tensor({0.f, 1.f}),
                     torch::randn({2, 3})};
  const auto actions = s.ppo->act(obs);
  EXPECT_EQ(actions.sizes(), (torch::IntArrayRef{2, 2}));
  s.ppo->process_env_step(step);
  EXPECT_THROW(s.ppo->update(obs), std::logic_error);
  s.ppo->act(obs);
  s.ppo->process_env_step(step);
  const UpdateStats stats = s.ppo->update(obs);
  std::vector<std::string> names;
  for (const auto& [name, value] : stats) {
    names.push_back(name);
    // the calibration's shares are NaN until a sampled state's episode has ended
    if (name.rfind("critic/", 0) != 0 || name.ends_with("resolved")) {
      EXPECT_TRUE(std::isfinite(value)) << name;
    }
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{
                "surrogate_loss", "value_loss", "entropy", "kl", "clip_fraction", "learning_rate",
                "action_std", "critic/calibration_error", "critic/below_q05", "critic/below_q01",
                "critic/terminal_below_q05", "critic/terminal_below_q01", "critic/resolved",
                "critic/terminal_resolved", "critic/seconds"}));
  // the next rollout starts over
  s.ppo->act(obs);
  s.ppo->process_env_step(step);
  EXPECT_THROW(s.ppo->update(obs), std::logic_error);
}

TEST(Ppo, OptimizeRaisesTheProbabilityOfActionsWithPositiveAdvantage) {
  TinyPpo s(CriticKind::kExpected, 1, 64, 1);
  s.config.ppo.epochs = 1;
  s.config.ppo.minibatches = 1;
  s.config.ppo.entropy_coef = 0;
  Ppo ppo(s.policy, s.config.ppo, s.config.critic, s.config.risk.metric, 64, 1, 1);
  Rollout r(1, 64, s.shape);
  torch::NoGradGuard no_grad;
  r.obs = torch::randn({1, 64, 3});
  r.means = s.policy->actor->mean(r.obs[0]).unsqueeze(0);
  r.actions = r.means + 0.5;  // every action half a unit above the mean
  r.log_probs = s.policy->actor->log_prob(r.means[0], r.actions[0]).unsqueeze(0);
  r.advantages = torch::ones({1, 64});
  r.value_targets = torch::zeros({1, 64, 1});
  r.values = torch::zeros({1, 64, 1});
  const auto before = r.log_probs.mean().item<double>();
  auto generator = at::make_generator<at::CPUGeneratorImpl>(1);
  {
    torch::AutoGradMode grad(true);
    ppo.optimize(r, generator);
  }
  const auto after =
      s.policy->actor->log_prob(s.policy->actor->mean(r.obs[0]), r.actions[0]).mean();
  EXPECT_GT(after.item<double>(), before);
}

TEST(Ppo, AdaptiveScheduleDividesTheRateByOnePointFiveWhenTheKlIsTooLarge) {
  TinyPpo s(CriticKind::kExpected, 1, 32, 1);
  s.config.ppo.epochs = 1;
  s.config.ppo.minibatches = 2;  // the first minibatch sees KL 0, the second a positive one
  s.config.ppo.desired_kl = 1e-12;
  Ppo ppo(s.policy, s.config.ppo, s.config.critic, s.config.risk.metric, 32, 1, 1);
  Rollout r(1, 32, s.shape);
  {
    torch::NoGradGuard no_grad;
    r.obs = torch::randn({1, 32, 3});
    r.means = s.policy->actor->mean(r.obs[0]).unsqueeze(0);
    r.actions = r.means + torch::randn({1, 32, 2});
    r.log_probs = s.policy->actor->log_prob(r.means[0], r.actions[0]).unsqueeze(0);
  }
  r.advantages = torch::randn({1, 32});
  r.value_targets = torch::randn({1, 32, 1});
  auto generator = at::make_generator<at::CPUGeneratorImpl>(1);
  const auto stats = ppo.optimize(r, generator);
  EXPECT_NEAR(ppo.learning_rate(), 1e-3 / 1.5, 1e-12);
  EXPECT_NEAR(stat(stats, "learning_rate"), 1e-3 / 1.5, 1e-12);
  s.config.ppo.schedule = LearningRateSchedule::kFixed;
  Ppo fixed(s.policy, s.config.ppo, s.config.critic, s.config.risk.metric, 32, 1, 1);
  fixed.optimize(r, generator);
  EXPECT_DOUBLE_EQ(fixed.learning_rate(), 1e-3);
}

}  // namespace
}  // namespace dppo
