// SAC / DSAC: the squashed density, the critics' target on hand-set critics, the temperature, the
// Polyak update, the replay ring, and a short run that solves the pendulum.
#include "dppo/algo/sac.h"

#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <filesystem>

#include "dppo/algo/algorithm_traits.h"
#include "dppo/checkpoint/checkpoint.h"
#include "dppo/config/config_file.h"
#include "dppo/config/make_algorithm.h"
#include "dppo/eval/risk_sweep.h"
#include "dppo/runner/trainer.h"

namespace dppo {
namespace {

constexpr int64_t kObs = 3, kActions = 2, kBetaColumn = 2;

TrainConfig tiny_config(AlgorithmKind algorithm, int quantiles) {
  TrainConfig config;
  config.algorithm = algorithm;
  config.critic.kind =
      algorithm == AlgorithmKind::kDsac ? CriticKind::kQuantile : CriticKind::kExpected;
  config.critic.num_quantiles = quantiles;
  config.policy.actor_hidden = config.policy.critic_hidden = {8};
  config.policy.normalize_observations = false;
  config.sac.replay_size = 100;
  config.sac.batch_size = 16;
  config.sac.gamma = 0.9;
  config.risk.metric = RiskMetric::kNeutral;
  return config;
}

std::unique_ptr<Sac> tiny_sac(const TrainConfig& config) {
  torch::manual_seed(0);
  EnvSpec spec;
  spec.num_obs = kObs, spec.num_actions = kActions, spec.beta_column = kBetaColumn;
  auto algorithm = make_algorithm(config, spec, 1);
  return std::unique_ptr<Sac>(static_cast<Sac*>(algorithm.release()));
}

// Makes a network output `values` for every input: zero weights in its last layer.
void set_constant_output(const torch::nn::Sequential& net, const std::vector<float>& values) {
  torch::NoGradGuard no_grad;
  auto* last = net->ptr(net->size() - 1)->as<torch::nn::LinearImpl>();
  last->weight.zero_();
  last->bias.copy_(torch::tensor(values));
}

Transitions random_batch(int64_t n, torch::Generator& g) {
  return {torch::randn({n, kObs}, g), 2 * torch::rand({n, kActions}, g) - 1, torch::randn({n}, g),
          torch::zeros({n}), torch::randn({n, kObs}, g)};
}

// Every algorithm has its row, and the row decides what it gets: a squashed actor exactly for the
// off-policy ones, and the critic kind validation asks of it.
TEST(AlgorithmTraits, EveryAlgorithmHasARowThatDecidesItsActorAndCritic) {
  EnvSpec spec;
  spec.num_obs = 4, spec.num_actions = 2, spec.beta_column = 3;
  for (const auto& [kind, name] : kAlgorithmNames.entries) {
    const AlgorithmTraits& traits = algorithm_traits(kind);
    TrainConfig config;
    config.algorithm = kind;
    EXPECT_EQ(policy_shape(config, spec).action_limit > 0, traits.off_policy) << name;
    for (const CriticKind critic : {CriticKind::kExpected, CriticKind::kQuantile}) {
      config.critic.kind = critic;
      const bool accepted = !traits.critic || *traits.critic == critic;
      if (accepted) {
        EXPECT_NO_THROW(validate(config)) << name;
      } else {
        EXPECT_THROW(validate(config), ConfigError) << name;
      }
    }
  }
  EXPECT_FALSE(algorithm_traits(AlgorithmKind::kPpo).off_policy);
  EXPECT_TRUE(algorithm_traits(AlgorithmKind::kDsac).off_policy);
}

TEST(SquashedGaussian, LogProbIsTheDensityOfTheTanhOfTheGaussian) {
  // the density of u = tanh(x) by numeric differentiation of its CDF Phi((atanh(u) - mean) / std)
  auto g = at::make_generator<at::CPUGeneratorImpl>(3);
  const auto mean = torch::tensor({{0.3, -1.2}}, torch::kDouble).expand({500, 2});
  const auto log_std =
      torch::tensor({{std::log(0.8), std::log(1.7)}}, torch::kDouble).expand({500, 2});
  const auto draw = sample_squashed(mean.to(torch::kFloat), log_std.to(torch::kFloat), g);
  const auto u = draw.actions.to(torch::kDouble).clamp(-0.999, 0.999);
  const auto cdf = [&](const torch::Tensor& v) {
    return 0.5 * torch::erfc(-(torch::atanh(v) - mean) / (log_std.exp() * std::sqrt(2.0)));
  };
  const double h = 1e-6;
  const auto density = ((cdf(u + h) - cdf(u - h)) / (2 * h)).prod(1);
  const auto expected = density.log();
  const auto error = (draw.log_probs.to(torch::kDouble) - expected).abs();
  const auto ok = u.abs().lt(0.99).all(1);  // away from the edges, where float tanh saturates
  EXPECT_GT(ok.sum().item<int64_t>(), 300);
  EXPECT_LT(error.index({ok}).max().item<double>(), 2e-3);
  EXPECT_TRUE(draw.actions.abs().le(1).all().item<bool>());
}

TEST(SquashedGaussian, SamplesFollowTheirDensity) {
  // a histogram of 200 000 one-dimensional draws against exp(log pi) at the bin centres
  auto g = at::make_generator<at::CPUGeneratorImpl>(4);
  const int64_t n = 200000;
  const auto draw = sample_squashed(torch::full({n, 1}, 0.5f), torch::full({n, 1}, -0.3f), g);
  const auto histogram = torch::histc(draw.actions.squeeze(1), 20, -1, 1) / (n * 0.1);
  for (int b = 2; b < 18; ++b) {
    const double centre = -1 + 0.1 * (b + 0.5);
    const double x = std::atanh(centre), s = std::exp(-0.3);
    const double pdf = std::exp(-0.5 * std::pow((x - 0.5) / s, 2)) / (s * std::sqrt(2 * M_PI)) /
                       (1 - centre * centre);
    EXPECT_NEAR(histogram[b].item<double>(), pdf, 0.03 + 0.05 * pdf) << "bin " << b;
  }
}

TEST(Sac, CriticTargetIsRewardPlusDiscountedMinimumSoftValueAndOnlyRewardAtTermination) {
  for (const int quantiles : {1, 3}) {
    const auto kind = quantiles == 1 ? AlgorithmKind::kSac : AlgorithmKind::kDsac;
    auto sac = tiny_sac(tiny_config(kind, quantiles));
    set_constant_output(sac->target_critic(0),
                        quantiles == 1 ? std::vector<float>{2} : std::vector<float>{1, 5, 2});
    set_constant_output(sac->target_critic(1),
                        quantiles == 1 ? std::vector<float>{3} : std::vector<float>{3, 4, 0});
    const auto next_obs = torch::randn({2, kObs});
    const auto rewards = torch::tensor({0.5f, -1.f}), terminated = torch::tensor({0.f, 1.f});
    // the next actions the target draws: the same generator state, drawn here by hand
    auto replay_generator = sac->generator().clone();
    const auto [mean, log_std] = sac->policy()->actor->mean_and_log_std(next_obs);
    const auto log_pi = sample_squashed(mean, log_std, replay_generator).log_probs.detach();
    const auto target = sac->critic_target(next_obs, rewards, terminated);
    const std::vector<float> minimum =
        quantiles == 1 ? std::vector<float>{2} : std::vector<float>{1, 4, 0};
    for (int k = 0; k < quantiles; ++k) {
      const double soft = minimum[k] - sac->alpha() * log_pi[0].item<double>();
      EXPECT_NEAR(target[0][k].item<double>(), 0.5 + 0.9 * soft, 1e-5) << "quantile " << k;
      EXPECT_NEAR(target[1][k].item<double>(), -1.0, 1e-6) << "terminated: reward only";
    }
  }
}

TEST(Sac, DsacWithOneQuantileHasSacsTarget) {
  auto sac = tiny_sac(tiny_config(AlgorithmKind::kSac, 1));
  auto dsac = tiny_sac(tiny_config(AlgorithmKind::kDsac, 1));
  auto g = at::make_generator<at::CPUGeneratorImpl>(9);
  const auto batch = random_batch(32, g);
  EXPECT_TRUE(
      torch::allclose(sac->critic_target(batch.next_obs, batch.rewards, batch.terminated),
                      dsac->critic_target(batch.next_obs, batch.rewards, batch.terminated)));
}

TEST(Sac, TemperatureRisesBelowTheTargetEntropyAndFallsAbove) {
  for (const double target_per_action : {5.0, -20.0}) {
    auto config = tiny_config(AlgorithmKind::kSac, 1);
    config.sac.target_entropy_per_action = target_per_action;
    auto sac = tiny_sac(config);
    auto g = at::make_generator<at::CPUGeneratorImpl>(2);
    const double before = sac->alpha();
    for (int i = 0; i < 20; ++i) sac->gradient_step(random_batch(16, g));
    // the squashed entropy of a 2-D action is at most 2 log 2 ~ 1.4 < 10 and above -40
    if (target_per_action > 0) {
      EXPECT_GT(sac->alpha(), before * 1.01);
    } else {
      EXPECT_LT(sac->alpha(), before / 1.01);
    }
  }
}

TEST(Sac, PolyakMovesTargetsByOneMinusPolyakOfTheGap) {
  auto config = tiny_config(AlgorithmKind::kSac, 1);
  config.sac.polyak = 0.9;
  auto sac = tiny_sac(config);
  torch::NoGradGuard no_grad;
  for (int i = 0; i < 2; ++i) {
    for (auto& p : sac->critic(i)->parameters()) p.fill_(1);
    for (auto& p : sac->target_critic(i)->parameters()) p.fill_(0);
  }
  sac->update_targets();
  sac->update_targets();
  for (int i = 0; i < 2; ++i) {
    for (const auto& p : sac->target_critic(i)->parameters()) {
      EXPECT_TRUE(torch::allclose(p, torch::full_like(p, 0.19)));  // 0.1, then 0.1 + 0.9 * 0.1
    }
  }
}

TEST(ReplayBuffer, RingOverwritesTheOldestAndSamplesUniformly) {
  ReplayBuffer replay(10, 1, 1);
  const auto rows = [](int from, int count) {
    const auto ids = torch::arange(from, from + count, torch::kFloat);
    return Transitions{ids.unsqueeze(1), ids.unsqueeze(1), ids, torch::zeros({count}),
                       ids.unsqueeze(1) + 1};
  };
  replay.add(rows(0, 7));
  EXPECT_EQ(replay.size(), 7);
  replay.add(rows(7, 7));  // wraps: ids 0-3 are overwritten
  EXPECT_EQ(replay.size(), 10);
  auto g = at::make_generator<at::CPUGeneratorImpl>(1);
  const auto& batch = replay.sample(100000, g);
  EXPECT_TRUE(torch::equal(batch.next_obs.squeeze(1), batch.rewards + 1));  // rows stay whole
  const auto counts = torch::bincount(batch.rewards.to(torch::kLong), {}, 14);
  for (int id = 0; id < 4; ++id) EXPECT_EQ(counts[id].item<int64_t>(), 0) << id;
  for (int id = 4; id < 14; ++id) {
    EXPECT_NEAR(counts[id].item<double>(), 10000, 500) << id;  // 5 sigma of a binomial
  }
  replay.add(rows(100, 25));  // more than it holds: the newest 10 remain
  const auto& newest = replay.sample(2000, g);
  EXPECT_GE(newest.rewards.min().item<float>(), 115);
}

TEST(Sac, ATimeoutIsStoredWithItsTrueLastObservationAndNotAsTerminal) {
  auto config = tiny_config(AlgorithmKind::kSac, 1);
  config.sac.learning_starts = 0;
  auto sac = tiny_sac(config);
  const auto obs = torch::tensor({{1.f, 2.f, 0.f}, {3.f, 4.f, 0.f}, {5.f, 6.f, 0.f}});
  const auto actions = sac->act(obs);
  EXPECT_TRUE(actions.abs().le(config.sac.action_limit).all().item<bool>());
  // env 0 goes on, env 1 times out, env 2 terminates; the envs reset those two
  const auto final_obs = torch::tensor({{0.f, 0.f, 0.f}, {7.f, 8.f, 0.f}, {9.f, 9.f, 0.f}});
  sac->process_env_step({torch::tensor({0.1f, 0.2f, 0.3f}), torch::tensor({0.f, 0.f, 1.f}),
                         torch::tensor({0.f, 1.f, 0.f}), final_obs});
  const auto next = torch::tensor({{1.5f, 2.5f, 0.f}, {-1.f, -1.f, 0.f}, {-2.f, -2.f, 0.f}});
  sac->update(next);  // completes the transition (too few rows to learn from yet)
  ASSERT_EQ(sac->replay().size(), 3);
  auto g = at::make_generator<at::CPUGeneratorImpl>(0);
  const auto& rows = sac->replay().sample(300, g);
  for (int64_t i = 0; i < 300; ++i) {
    const int env = static_cast<int>(std::lround(rows.obs[i][0].item<float>() - 1) / 2);
    const auto expected_next = env == 0 ? next[0] : final_obs[env];
    EXPECT_TRUE(torch::equal(rows.next_obs[i], expected_next)) << "env " << env;
    EXPECT_EQ(rows.terminated[i].item<float>(), env == 2 ? 1.f : 0.f) << "env " << env;
    EXPECT_TRUE(torch::allclose(rows.actions[i] * config.sac.action_limit, actions[env]));
  }
}

TEST(Sac, ShortRunSolvesThePendulumSwingUp) {
  // configs/pendulum_sac.toml: 51 k samples (PPO needs configs/pendulum_ppo.toml's 1 M)
  TrainConfig config;
  apply_config_file(config, DPPO_SOURCE_DIR "/configs/pendulum_sac.toml");
  const auto dir = std::filesystem::temp_directory_path() / "dppo_sac_pendulum";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  train(config, {dir, false, nullptr, false});
  LoadedPolicy loaded = load_policy(dir / "latest.pt");
  const auto rows = risk_sweep(loaded, {0.0}, 50, 7);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_GT(rows[0].mean_return, -400) << "random actions score about -1200";
  // resumed, it goes on without the replay buffer and says so
  config.runner.iterations = 102;
  const auto resumed = train(config, {dir, true, nullptr, false});
  EXPECT_EQ(resumed.iterations, 102);
}

}  // namespace
}  // namespace dppo
