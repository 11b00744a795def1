// What a task receives from the assembly above it (config/task_registry.h) besides its own config
// section, and what it may give back, so that no task depends on the whole run's config.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dppo/risk/distortion.h"

namespace dppo {

// How the envs are used.
struct TaskOptions {
  bool evaluation = false;  // deterministic evaluation setup (no randomisation beyond the task's)
  std::optional<double>
      beta;  // fixed beta for every env; otherwise sampled from the training range
};

// The run-wide settings a task's envs depend on.
struct TaskContext {
  uint64_t seed = 0;       // the run's seed (terrain, randomised models)
  BetaRange beta_range{};  // where beta is drawn from when TaskOptions::beta is unset
  int num_threads = 0;     // env stepping threads, 0 = all cores
};

// A reward-shaping baseline of the paper (PPO1, PPO2): a method of its own, reported at its betas.
struct RewardShapingBaseline {
  std::string name;
  std::vector<double> sweep_betas;
};

}  // namespace dppo
