// Checkpoints of real (untrained) policies for tests that need one.
#pragma once

#include <torch/torch.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "dppo/algo/ppo.h"
#include "dppo/runner/checkpoint.h"

namespace dppo::testing {

// A real (untrained) quadruped policy checkpoint.
inline std::filesystem::path flat_checkpoint() {
  // per process: ctest runs the tests of this file in parallel processes
  const auto dir =
      std::filesystem::temp_directory_path() / ("dppo_viz_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "flat.pt";
  if (std::filesystem::exists(path)) return path;
  TrainConfig config;
  config.task = "locomotion_flat";
  config.critic.num_quantiles = 16;
  config.policy.actor_hidden = config.policy.critic_hidden = {32};
  torch::manual_seed(0);
  ActorCritic policy(PolicyShape{49, 12, 48, config.critic.outputs()}, config.policy);
  Ppo ppo(policy, config.ppo, config.critic, config.risk.metric, 1, 1, 1);
  save_checkpoint(path, config, ppo, {});
  return path;
}

}  // namespace dppo::testing
