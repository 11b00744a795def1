// The locomotion reward: its terms, the paper's reward-shaping baselines (PPO1, PPO2) and how
// evaluations score them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dppo/config/config_file.h"
#include "dppo/config/task_registry.h"
#include "dppo/tasks/locomotion/locomotion_env.h"

namespace dppo {
namespace {

TEST(Rewards, TermsAndShapingBaselines) {
  RewardsConfig config;
  RewardState s;
  s.command = {1.0, 0.0, 0.0};
  s.lin_vel = {0.5, 0.0, 0.0};
  s.touchdown_air_time = {0.7, 0.0, 0.3, 0.0};
  const auto terms = reward_terms(config, 0.02);
  std::vector<double> values;
  for (const auto& t : terms) values.push_back(t.scale * t.function(s, config));
  auto value_of = [&](const std::string& name) {
    for (size_t k = 0; k < terms.size(); ++k)
      if (terms[k].name == name) return values[k];
    ADD_FAILURE() << name;
    return 0.0;
  };
  EXPECT_NEAR(value_of("tracking_lin_vel"), 0.02 * std::exp(-0.25 / 0.25), 1e-12);
  EXPECT_NEAR(value_of("feet_air_time"), 0.02 * ((0.7 - 0.5) + (0.3 - 0.5)), 1e-12);
  EXPECT_NEAR(value_of("alive"), 0.02, 1e-12);
  config.scales.orientation = 0;  // zero scales are dropped
  for (const auto& t : terms) EXPECT_NE(t.name, "orientation");

  double sum = 0;
  for (double v : values) sum += v;
  config.only_positive = false;
  EXPECT_NEAR(combine_rewards(terms, values, config, 0.3), sum, 1e-12);
  config.shaping = RewardShaping::kPpo1;
  EXPECT_NEAR(combine_rewards(terms, values, config, 2.0), sum + value_of("tracking_lin_vel"),
              1e-12);
  config.shaping = RewardShaping::kPpo2;
  EXPECT_NEAR(combine_rewards(terms, values, config, 0.0), sum, 1e-9);
  EXPECT_LT(combine_rewards(terms, values, config, 0.25), sum);  // averse: low terms weigh more
  EXPECT_GT(combine_rewards(terms, values, config, -0.25), sum);
  config.shaping = RewardShaping::kNone;
  config.only_positive = true;
  std::vector<double> negative(values.size(), -1.0);
  EXPECT_EQ(combine_rewards(terms, negative, config, 0.0), 0.0);
}

// Episode metrics of one env walking 20 fixed actions at a fixed beta under a reward shaping.
std::vector<double> shaped_episode(RewardShaping shaping, double beta, double* training_return) {
  TrainConfig config;
  config.locomotion.rewards.shaping = shaping;
  auto world = make_locomotion_world(config.locomotion, task_context(config), {true, beta}, false);
  LocomotionEnv env(world, 0);
  Rng rng(1);
  env.reset(rng);
  float action[kNumJoints];
  *training_return = 0;
  for (int k = 0; k < 20; ++k) {
    for (int j = 0; j < kNumJoints; ++j) action[j] = 0.3f * std::sin(0.5f * k + j);
    *training_return += env.step(action, rng).reward;
  }
  std::vector<double> out(locomotion_spec(*world).episode_metrics.size());
  env.episode_metrics(out.data());
  return out;
}

TEST(LocomotionEnv, ShapingBaselinesAreScoredOnTheOriginalReward) {
  const auto spec =
      locomotion_spec(*make_locomotion_world(LocomotionConfig{}, {}, {true, 0.0}, false));
  ASSERT_EQ(spec.return_metric, "original_return");
  const size_t original =
      std::find(spec.episode_metrics.begin(), spec.episode_metrics.end(), "original_return") -
      spec.episode_metrics.begin();
  double plain = 0, ppo1_zero = 0, ppo1_two = 0, ppo2 = 0;
  const auto none = shaped_episode(RewardShaping::kNone, 0.0, &plain);
  EXPECT_NEAR(none[original], plain, 1e-5);  // unshaped: the two returns are one
  // PPO1 at beta 0 drops the tracking reward, at 2 doubles it; PPO2 at 0.25 weighs low terms
  // more: their training returns differ, the original return of the same walk does not
  const auto zero = shaped_episode(RewardShaping::kPpo1, 0.0, &ppo1_zero);
  const auto two = shaped_episode(RewardShaping::kPpo1, 2.0, &ppo1_two);
  const auto averse = shaped_episode(RewardShaping::kPpo2, 0.25, &ppo2);
  EXPECT_LT(ppo1_zero, plain - 1e-3);
  EXPECT_GT(ppo1_two, plain + 1e-3);
  EXPECT_LT(ppo2, plain - 1e-3);
  for (const auto* metrics : {&zero, &two, &averse}) {
    EXPECT_NEAR((*metrics)[original], none[original], 1e-9);
  }
}

TEST(LocomotionConfig, ShapingBaselinesNeedACriticThatSeesBeta) {
  TrainConfig config;
  config.task = "locomotion_flat";
  config.critic.kind = CriticKind::kExpected;
  config.risk.beta_range = {0.0, 2.0};
  config.locomotion.rewards.shaping = RewardShaping::kPpo1;
  try {
    validate(config);
    FAIL() << "accepted a shaped reward with a critic blind to beta";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("policy.critic_sees_beta"), std::string::npos);
  }
  config.policy.critic_sees_beta = true;
  EXPECT_NO_THROW(validate(config));
  const std::string configs = std::string(DPPO_SOURCE_DIR) + "/configs/";
  for (const char* terrain : {"locomotion_flat.toml", "locomotion_rough.toml"}) {
    for (const char* method : {"methods/ppo1.toml", "methods/ppo2.toml"}) {
      TrainConfig shipped;
      apply_config_file(shipped, configs + terrain);
      apply_config_file(shipped, configs + method);
      EXPECT_NE(shipped.locomotion.rewards.shaping, RewardShaping::kNone) << method;
      EXPECT_NO_THROW(validate(shipped)) << method << " on " << terrain;
    }
  }
}

}  // namespace
}  // namespace dppo
