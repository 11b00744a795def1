// The configuration of a training run: plain structs with defaults and units, grouped like
// legged_gym. TOML is read only at the command-line boundary (config/config_file.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dppo/config/locomotion_config.h"
#include "dppo/risk/distortion.h"

namespace dppo {

struct EnvConfig {
  int num_envs = 128;   // parallel environment instances
  int num_threads = 0;  // env stepping threads; 0 = all cores
};

struct RiskConfig {
  std::string metric = "wang";  // neutral | wang | cvar | var
  // training range of beta, sampled uniformly per env with the command; empty = the metric's
  // default (wang [-1.5, 1.5], cvar (0, 1])
  std::vector<double> beta_range;
};

struct PolicyConfig {
  std::vector<int> actor_hidden = {64, 64};
  std::vector<int> critic_hidden = {64, 64};
  std::string activation = "elu";  // elu | relu | tanh
  double init_noise_std = 1.0;
  double min_noise_std = 0.01;  // log-std is clamped from below at log(min_noise_std)
  bool normalize_observations = true;
  bool critic_sees_beta = false;  // the paper's critic does not: beta enters only via the metric
};

struct CriticConfig {
  std::string kind = "quantile";  // expected (PPO) | quantile (DPPO)
  int num_quantiles = 50;
  std::string loss = "energy";  // energy | quantile_huber | quantile_l1 (quantile kind only)
  int energy_samples = 0;  // 0 = exact over all quantiles; > 0 = resample this many (authors: 100)
  double huber_kappa = 1.0;
  double sr_lambda = 1.0;  // SR(lambda) target mixing: 0 = 1-step, 1 = N-step
};

struct PpoConfig {
  int epochs = 5;
  int minibatches = 4;
  double clip = 0.2;
  double entropy_coef = 0.01;
  double value_coef = 1.0;
  bool clip_value_loss = true;  // expected critic only
  double max_grad_norm = 1.0;
  double learning_rate = 1e-3;
  std::string schedule = "adaptive";  // adaptive (on KL) | fixed
  double desired_kl = 0.01;
  double gamma = 0.99;
  double lambda = 0.95;  // GAE
  bool normalize_advantages = true;
};

struct RunnerConfig {
  int iterations = 300;
  int steps_per_env = 32;  // rollout length per iteration
  int save_interval = 50;  // iterations between numbered checkpoints (latest.pt is every iteration)
  int torch_threads = 0;   // 0 = all cores
};

struct RiskyBridgeConfig {
  double goal_x = 6.0;         // m, the goal line x = goal_x; start at x = 0
  double pit_x_min = 2.0;      // m, the pit lies beside the walkway (y < 0) for x in
  double pit_x_max = 4.0;      // m   [pit_x_min, pit_x_max]; elsewhere y = 0 is a wall
  double walkway_width = 2.0;  // m, walkable y in [0, walkway_width]
  double bridge_width = 0.5;   // m, the fast strip along the pit edge: "taking the bridge"
  double max_step = 0.25;      // m per step at full speed (action clipped to [-1, 1]^2, norm 1)
  double slow_speed = 0.5;     // speed factor at gust_push or more from the edge (linear closer)
  double gust_probability = 0.04;       // per step beside the pit
  double gust_push = 1.0;               // m, a gust pushes toward the pit by U(0, gust_push)
  double start_y = 1.0;                 // m
  double start_noise = 0.1;             // m, uniform start offset in y (evaluation)
  double train_spawn_half_width = 0.8;  // m, uniform start offset in y while training
  double progress_reward = 4.0;         // per m of x gained
  double step_cost = 0.5;               // per step
  double goal_reward = 4.0;
  double fall_penalty = 3.0;
  int max_steps = 60;  // timeout
};

struct TrainConfig {
  std::string task = "risky_bridge";
  uint64_t seed = 1;
  EnvConfig env;
  RiskConfig risk;
  PolicyConfig policy;
  CriticConfig critic;
  PpoConfig ppo;
  RunnerConfig runner;
  RiskyBridgeConfig risky_bridge;
  LocomotionConfig locomotion;
};

// Derived values, computed rather than stored.
RiskMetric risk_metric(const TrainConfig& config);
BetaRange beta_range(const TrainConfig& config);
bool is_distributional(const TrainConfig& config);

}  // namespace dppo
