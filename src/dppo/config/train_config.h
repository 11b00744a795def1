// The configuration of a training run: the sections of each part (plain structs with defaults
// and units, declared by their parts) gathered in one struct. TOML is read only at the
// command-line boundary (config/config_file.h).
#pragma once

#include <cstdint>
#include <string>

#include "dppo/algo/algorithm_kind.h"
#include "dppo/algo/critic_config.h"
#include "dppo/algo/ppo_config.h"
#include "dppo/algo/sac_config.h"
#include "dppo/nn/policy_config.h"
#include "dppo/risk/risk_config.h"
#include "dppo/tasks/locomotion/locomotion_config.h"
#include "dppo/tasks/pendulum/pendulum_config.h"
#include "dppo/tasks/risky_bridge/risky_bridge_config.h"

namespace dppo {

struct EnvConfig {
  int num_envs = 128;   // parallel environment instances
  int num_threads = 0;  // env stepping threads; 0 = all cores
};

struct RunnerConfig {
  int iterations = 300;
  int steps_per_env = 32;  // rollout length per iteration
  int save_interval = 50;  // iterations between numbered checkpoints (latest.pt is every iteration)
  int torch_threads = 0;   // 0 = all cores
  bool tensorboard = true;  // TensorBoard event files in the run directory
};

struct TrainConfig {
  std::string task = "risky_bridge";
  uint64_t seed = 1;
  AlgorithmKind algorithm = AlgorithmKind::kPpo;
  EnvConfig env;
  RiskConfig risk;
  PolicyConfig policy;
  CriticConfig critic;
  PpoConfig ppo;
  SacConfig sac;  // algorithm = sac | dsac
  RunnerConfig runner;
  // task sections (each task's keys are declared in its folder, its section listed in
  // config/task_registry.cc)
  RiskyBridgeConfig risky_bridge;
  LocomotionConfig locomotion;
  PendulumConfig pendulum;
};

}  // namespace dppo
