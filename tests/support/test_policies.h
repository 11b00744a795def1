// Checkpoints of real (untrained) policies for tests that need one.
#pragma once

#include <torch/torch.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "dppo/checkpoint/checkpoint.h"
#include "dppo/config/make_algorithm.h"
#include "dppo/config/task_registry.h"

namespace dppo::testing {

// An untrained policy of `config`'s task, saved once per process as `name` (ctest runs the tests
// of a file in parallel processes).
inline std::filesystem::path untrained_checkpoint(const TrainConfig& config,
                                                  const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("dppo_test_policies_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  if (std::filesystem::exists(path)) return path;
  const EnvSpec spec = make_task(config, {}, 1)->spec();
  torch::manual_seed(0);
  save_checkpoint(path, config, *make_algorithm(config, spec, 1), {});
  return path;
}

// A real (untrained) quadruped policy checkpoint, flat ground.
inline std::filesystem::path flat_checkpoint() {
  TrainConfig config;
  config.task = "locomotion_flat";
  config.critic.num_quantiles = 16;
  config.policy.actor_hidden = config.policy.critic_hidden = {32};
  return untrained_checkpoint(config, "flat.pt");
}

// A real (untrained) risky_bridge policy checkpoint, small networks.
inline std::filesystem::path bridge_checkpoint() {
  TrainConfig config;
  config.critic.num_quantiles = 8;
  config.policy.actor_hidden = config.policy.critic_hidden = {16};
  return untrained_checkpoint(config, "bridge.pt");
}

}  // namespace dppo::testing
