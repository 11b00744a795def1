#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "dppo/config/task_registry.h"
#include "dppo/tasks/locomotion/observation.h"
#include "dppo/tasks/pendulum/pendulum.h"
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

// play and record put a task's robot in a scene with the height field its policy reads: the
// registry's flag has to be what the task's observation holds
TEST(Tasks, ALeggedRobotScansWhereItsObservationHoldsTheScan) {
  EXPECT_EQ(legged_robot_tasks(),
            (std::vector<std::string>{"locomotion_flat", "locomotion_rough"}));
  for (const auto& name : task_names()) {
    const auto robot = legged_robot(name);
    if (!robot) continue;
    TrainConfig config;
    config.task = name;
    const int num_obs = make_task(config, {}, 1)->spec().num_obs;
    EXPECT_EQ(num_obs, kProprioceptiveObs + 1 + (robot->height_scan ? kHeightScanPoints : 0))
        << name;  // + 1: beta
  }
  EXPECT_FALSE(legged_robot("risky_bridge"));
  EXPECT_FALSE(legged_robot("nope"));
}

class RiskyBridgeTest : public testing::Test {
 protected:
  RiskyBridgeConfig config;
  Rng rng{1};
};

// Walks straight ahead from start_y; returns (steps, return, metrics).
enum BridgeMetric { kTookBridge, kTouchedEdge, kFell, kReachedGoal };
struct Walk {
  int steps = 0;
  double total = 0;
  double metrics[4] = {};
};
Walk walk_straight(RiskyBridgeConfig config, double start_y, Rng& rng) {
  config.start_y = start_y;
  config.start_noise = 0;
  RiskyBridgeEnv env(config, {-1.5, 1.5}, {true, 0.3});
  env.reset(rng);
  const float forward[2] = {1, 0};
  Walk w;
  Env::StepResult r;
  do {
    r = env.step(forward, rng);
    w.total += r.reward;
    ++w.steps;
  } while (!r.terminated && !r.timed_out);
  env.episode_metrics(w.metrics);
  return w;
}

TEST_F(RiskyBridgeTest, TheEdgeIsFastAndFarFromItIsSlow) {
  config.gust_probability = 0;
  // along the edge: full speed, 6 m at 0.25 m per step
  const Walk edge = walk_straight(config, 0.0, rng);
  EXPECT_EQ(edge.steps, 24);
  EXPECT_NEAR(edge.total, 6.0 * config.progress_reward - 24 * config.step_cost + config.goal_reward,
              1e-4);
  EXPECT_EQ(edge.metrics[kTookBridge], 1);
  EXPECT_EQ(edge.metrics[kTouchedEdge], 1);
  EXPECT_EQ(edge.metrics[kFell], 0);
  EXPECT_EQ(edge.metrics[kReachedGoal], 1);
  // at gust_push from the edge: half speed beside the pit, x in [2, 4] (x = 4 included)
  const Walk far = walk_straight(config, 1.0, rng);
  EXPECT_EQ(far.steps, 8 + 17 + 8);
  EXPECT_EQ(far.metrics[kTookBridge], 0);
  EXPECT_EQ(far.metrics[kReachedGoal], 1);
}

// Between, the speed factor is 1 - (1 - slow) (y / gust_push)^speed_exponent: at 0.5 m the step
// beside the pit is 0.25 x 0.875 = 7/32 m with the exponent 2 (2 m in 10 steps) and 0.25 x 0.75
// = 3/16 m with 1 (11 steps), all exact in binary
TEST_F(RiskyBridgeTest, SpeedRisesTowardTheEdgeByTheExponent) {
  config.gust_probability = 0;
  config.speed_exponent = 2;
  EXPECT_EQ(walk_straight(config, 0.5, rng).steps, 8 + 10 + 8);
  config.speed_exponent = 1;
  EXPECT_EQ(walk_straight(config, 0.5, rng).steps, 8 + 11 + 8);
}

TEST_F(RiskyBridgeTest, GustsPushEdgeWalkersIntoThePitButNotDistantOnes) {
  config.gust_probability = 1;
  const Walk edge = walk_straight(config, 0.1, rng);
  EXPECT_EQ(edge.metrics[kFell], 1);
  EXPECT_EQ(edge.metrics[kReachedGoal], 0);
  EXPECT_LT(edge.steps, 24);
  // beyond gust_push no single gust reaches the pit, and the walker moves on between gusts only
  // by its own steps: a walker at 1.9 m that never corrects drifts but stays out for 16 steps
  config.gust_push = 0.1;
  const Walk far = walk_straight(config, 1.9, rng);
  EXPECT_EQ(far.metrics[kFell], 0);
}

// The route is the walker's choice: one that holds a lane 0.9 m from the edge is pushed onto the
// strip now and then (touched_edge) but never takes the bridge; one on the edge takes it whenever
// it reaches the pit.
TEST_F(RiskyBridgeTest, AWalkerPushedOntoTheEdgeHasNotTakenTheBridge) {
  config.start_y = 0.9;
  config.start_noise = 0;
  const auto hold_lane = [&](double lane) {
    RiskyBridgeEnv env(config, {-1.5, 1.5}, {true, 0.0});
    double sums[4] = {};
    for (int episode = 0; episode < 2000; ++episode) {
      env.reset(rng);
      Env::StepResult r;
      float obs[3];
      do {  // steer back to the lane, the rest of the step forward
        env.observe(obs);
        const float dy = std::clamp<float>(4.0f * (lane - obs[1]), -1, 1);
        const float action[2] = {std::sqrt(1 - dy * dy), dy};
        r = env.step(action, rng);
      } while (!r.terminated && !r.timed_out);
      double metrics[4];
      env.episode_metrics(metrics);
      for (int m = 0; m < 4; ++m) sums[m] += metrics[m] / 2000;
    }
    return std::vector<double>(sums, sums + 4);
  };
  const auto cautious = hold_lane(0.9);
  EXPECT_EQ(cautious[kTookBridge], 0);
  EXPECT_GT(cautious[kTouchedEdge], 0.05);  // about 12% of episodes
  EXPECT_GT(cautious[kFell], 0.01);         // pushes beyond 0.9 m
  const auto edge = hold_lane(0.1);
  EXPECT_NEAR(edge[kTookBridge], 1, 1e-9);  // it is on the edge before the pit's first gust
  EXPECT_NEAR(edge[kTouchedEdge], 1, 1e-9);
}

// The gust of an episode's n-th step does not depend on the route taken: a walker that waits at
// the start for 4 steps meets, at every step it shares with a walker that set off at once beside
// the pit, the same gust (both or none, the same push).
TEST_F(RiskyBridgeTest, GustsDependOnTheStepNotOnTheRoute) {
  config.gust_probability = 0.5;
  config.gust_push = 0.1;  // never reaches the pit from y = 1.5
  config.start_y = 1.5;
  config.start_noise = 0;
  const auto gusts = [&](int wait) {
    Rng same_seed{7};
    RiskyBridgeEnv env(config, {-1.5, 1.5}, {true, 0.0});
    env.reset(same_seed);
    const float still[2] = {0, 0}, forward[2] = {1, 0};
    std::vector<double> push(40, -1.0);  // per step: the push beside the pit, -1 elsewhere
    float before[3], after[3];
    for (int step = 0; step < 40; ++step) {
      env.observe(before);
      if (env.step(step < wait ? still : forward, same_seed).terminated) break;
      env.observe(after);
      if (env.beside_pit()) push[step] = before[1] - after[1];
    }
    return push;
  };
  const auto at_once = gusts(0), waited = gusts(4);
  int shared = 0, pushed = 0;
  for (int step = 0; step < 40; ++step) {
    if (at_once[step] < 0 || waited[step] < 0) continue;
    ++shared;
    pushed += at_once[step] > 0;
    EXPECT_NEAR(at_once[step], waited[step], 1e-6) << step;
  }
  EXPECT_GT(shared, 5);
  EXPECT_GT(pushed, 1);
}

TEST_F(RiskyBridgeTest, ObservesTheFixedBeta) {
  RiskyBridgeEnv env(config, {-1.5, 1.5}, {true, 0.3});
  env.reset(rng);
  float obs[3];
  env.observe(obs);
  EXPECT_FLOAT_EQ(obs[2], 0.3f);
  EXPECT_NEAR(obs[1], config.start_y, config.start_noise);
}

TEST_F(RiskyBridgeTest, StandingStillTimesOut) {
  RiskyBridgeEnv env(config, {-1.5, 1.5}, {});
  env.reset(rng);
  float still[2] = {0, 0};
  Env::StepResult r;
  int steps = 0;
  while (!r.timed_out && !r.terminated) r = env.step(still, rng), ++steps;
  EXPECT_TRUE(r.timed_out);
  EXPECT_EQ(steps, config.max_steps);
}

TEST_F(RiskyBridgeTest, SampledBetaStaysInTheTrainingRange) {
  RiskyBridgeEnv env(config, {-0.5, 0.25}, {});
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

namespace dppo {
namespace {

TEST(Pendulum, OneStepOfTheGymDynamics) {
  PendulumEnv env(PendulumConfig{});
  Rng rng(1);
  env.reset(rng);
  env.set_state(0.5, 0.2);
  const float action = 0.5f;  // 1 N m
  const auto result = env.step(&action, rng);
  const double theta_dot = 0.2 + (3 * 10.0 / 2 * std::sin(0.5) + 3.0 * 1.0) * 0.05;
  EXPECT_NEAR(env.theta_dot(), theta_dot, 1e-12);
  EXPECT_NEAR(env.theta(), 0.5 + theta_dot * 0.05, 1e-12);
  EXPECT_NEAR(result.reward, -(0.25 + 0.1 * 0.04 + 0.001 * 1.0), 1e-6);
  EXPECT_FALSE(result.terminated);
  float obs[3];
  env.observe(obs);
  EXPECT_NEAR(obs[0], std::cos(env.theta()), 1e-6);
  EXPECT_NEAR(obs[1], std::sin(env.theta()), 1e-6);
}

TEST(Pendulum, SpeedIsClippedAndEpisodesTimeOut) {
  PendulumConfig config;
  config.max_steps = 3;
  PendulumEnv env(config);
  Rng rng(2);
  env.reset(rng);
  env.set_state(1.0, 7.9);
  const float push = 1.0f;
  EXPECT_FALSE(env.step(&push, rng).timed_out);
  EXPECT_DOUBLE_EQ(env.theta_dot(), 8.0);
  EXPECT_FALSE(env.step(&push, rng).timed_out);
  EXPECT_TRUE(env.step(&push, rng).timed_out);
  // the angle wraps: far below and far above upright cost the same
  PendulumEnv a(config), b(config);
  a.set_state(3.0, 0), b.set_state(3.0 - 4 * std::numbers::pi, 0);
  const float none = 0.f;
  EXPECT_NEAR(a.step(&none, rng).reward, b.step(&none, rng).reward, 1e-5);
}

}  // namespace
}  // namespace dppo
