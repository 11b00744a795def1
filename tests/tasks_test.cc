#include <gtest/gtest.h>

#include <cmath>

#include "dppo/tasks/registry.h"
#include "dppo/tasks/risky_bridge/risky_bridge.h"

namespace dppo {
namespace {

// Steps a task with a fixed action pattern and returns everything it produced.
std::vector<float> trace(const std::string& task, uint64_t seed, int threads) {
  TrainConfig config;
  config.task = task;
  config.env.num_threads = threads;
  auto env = make_task(config, {}, 16);
  const EnvSpec& spec = env->spec();
  env->reset(seed);
  std::vector<float> out;
  std::vector<float> actions(16 * spec.num_actions);
  for (int t = 0; t < 80; ++t) {
    for (size_t i = 0; i < actions.size(); ++i) actions[i] = std::sin(0.37f * (t + 3 * i));
    env->step(actions);
    for (auto spans : {env->obs(), env->rewards()})
      out.insert(out.end(), spans.begin(), spans.end());
    for (auto f : {env->terminated(), env->timed_out()}) out.insert(out.end(), f.begin(), f.end());
  }
  return out;
}

TEST(Tasks, EveryTaskStepsWithFiniteValuesAndIsDeterministic) {
  for (const auto& name : task_names()) {
    const auto a = trace(name, 5, 1);
    for (float x : a) ASSERT_TRUE(std::isfinite(x)) << name;
    EXPECT_EQ(a, trace(name, 5, 1)) << name << ": same seed, different result";
    EXPECT_EQ(a, trace(name, 5, 2)) << name << ": thread count changed the result";
    EXPECT_NE(a, trace(name, 6, 1)) << name << ": the seed has no effect";
  }
}

TEST(Tasks, UnknownTaskNamesTheKnownOnes) {
  TrainConfig config;
  config.task = "nope";
  try {
    make_task(config, {}, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("risky_bridge"), std::string::npos);
  }
}

class RiskyBridgeTest : public testing::Test {
 protected:
  RiskyBridgeConfig config;
  Rng rng{1};
  float forward[2] = {1, 0};
};

TEST_F(RiskyBridgeTest, WithoutGustsTheBridgeReachesTheGoal) {
  config.gust_probability = 0;
  config.start_noise = 0;
  RiskyBridgeEnv env(config, {-1.5, 1.5}, 0.3);
  env.reset(rng);
  double total = 0;
  Env::StepResult r;
  int steps = 0;
  bool crossed_bridge = false;
  do {
    r = env.step(forward, rng);
    total += r.reward;
    crossed_bridge |= env.on_bridge();
    ++steps;
  } while (!r.terminated && !r.timed_out);
  // 6 m at 0.25 m per step: 24 steps, all progress, the step costs and the goal reward
  EXPECT_EQ(steps, 24);
  EXPECT_TRUE(crossed_bridge);
  EXPECT_NEAR(total, 6.0 - 24 * config.step_cost + config.goal_reward, 1e-5);
  double metrics[3];
  env.episode_metrics(metrics);
  EXPECT_EQ(metrics[0], 1);  // took_bridge
  EXPECT_EQ(metrics[1], 0);  // fell
  EXPECT_EQ(metrics[2], 1);  // reached_goal
  float obs[3];
  env.observe(obs);
  EXPECT_FLOAT_EQ(obs[2], 0.3f);  // the fixed beta is observed
}

TEST_F(RiskyBridgeTest, CertainGustsPushIntoThePit) {
  config.gust_probability = 1;
  RiskyBridgeEnv env(config, {-1.5, 1.5}, std::nullopt);
  env.reset(rng);
  Env::StepResult r;
  for (int i = 0; i < 40 && !r.terminated; ++i) r = env.step(forward, rng);
  EXPECT_TRUE(r.terminated);
  double metrics[3];
  env.episode_metrics(metrics);
  EXPECT_EQ(metrics[1], 1);  // fell
  EXPECT_EQ(metrics[2], 0);
}

TEST_F(RiskyBridgeTest, StandingStillTimesOut) {
  RiskyBridgeEnv env(config, {-1.5, 1.5}, std::nullopt);
  env.reset(rng);
  float still[2] = {0, 0};
  Env::StepResult r;
  int steps = 0;
  while (!r.timed_out && !r.terminated) r = env.step(still, rng), ++steps;
  EXPECT_TRUE(r.timed_out);
  EXPECT_EQ(steps, config.max_steps);
}

TEST_F(RiskyBridgeTest, SampledBetaStaysInTheTrainingRange) {
  RiskyBridgeEnv env(config, {-0.5, 0.25}, std::nullopt);
  float obs[3];
  for (int i = 0; i < 200; ++i) {
    env.reset(rng);
    env.observe(obs);
    EXPECT_GE(obs[2], -0.5f);
    EXPECT_LE(obs[2], 0.25f);
  }
}

}  // namespace
}  // namespace dppo
