// Reward terms of the locomotion task: small named functions of the robot's state, kept apart
// from their weights. A table of the non-zero terms is built once; scales are per second and
// multiplied by the policy dt there.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "dppo/tasks/locomotion/locomotion_config.h"
#include "dppo/tasks/locomotion/robot.h"
#include "dppo/tasks/task_interface.h"

namespace dppo {

// What the reward terms read, filled once per policy step (base-frame velocities).
struct RewardState {
  std::array<double, 3> lin_vel{}, ang_vel{}, gravity{};
  std::array<double, 3> command{};  // vx, vy, yaw rate
  std::array<double, kNumJoints> torques{}, dof_vel{}, last_dof_vel{}, actions{}, last_actions{};
  std::array<double, kNumFeet> touchdown_air_time{};  // air time of feet that touched down now
  double collision_cost = 0;  // sum over thigh / shank contacts of min(1 + |F| / F0, max)
  // those contacts (above 0.1 N) and the bodies they touch: legged_gym pays once per body
  int collision_points = 0, collision_bodies = 0;
  double dt = 0.02;  // policy step, s
};

using RewardFunction = double (*)(const RewardState&, const RewardsConfig&);

struct RewardTerm {
  std::string name;
  RewardFunction function;
  double scale;     // per step (the config's per-second scale x dt)
  bool curriculum;  // scaled by the joint motion / torque penalty curriculum
};

// The non-zero terms of the config, in a fixed order.
std::vector<RewardTerm> reward_terms(const RewardsConfig& config, double dt);
// Names of every term (zero or not), for documentation and checks.
std::vector<std::string> reward_term_names();

// The per-step reward from the terms' values: the plain sum, or a shaping baseline of the paper
// (ppo1: tracking_lin_vel x beta; ppo2: the terms as Diracs, Wang-distorted mean x count),
// clipped at 0 when only_positive.
double combine_rewards(const std::vector<RewardTerm>& terms, const std::vector<double>& values,
                       const RewardsConfig& config, double beta);

// The reward of the terms' values without shaping (their sum, clipped at 0 when only_positive).
double original_reward(const std::vector<double>& values, const RewardsConfig& config);

// The paper's reward-shaping baseline of this config (PPO1 betas 0..2, PPO2 -0.25..0.25), if any.
std::optional<RewardShapingBaseline> locomotion_shaping(const RewardsConfig& config);

}  // namespace dppo
