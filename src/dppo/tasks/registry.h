// The list of tasks: one place that names every task and builds its batched environment.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dppo/config/train_config.h"
#include "dppo/env/vec_env.h"

namespace dppo {

struct TaskOptions {
  bool evaluation = false;  // deterministic evaluation setup (no randomisation beyond the task's)
  std::optional<double>
      beta;  // fixed beta for every env; otherwise sampled from the training range
};

std::vector<std::string> task_names();
// Both throw std::invalid_argument naming the known tasks for an unknown name.
void check_task(const std::string& name);
std::unique_ptr<VecEnv> make_task(const TrainConfig& config, const TaskOptions& options,
                                  int num_envs);

}  // namespace dppo
