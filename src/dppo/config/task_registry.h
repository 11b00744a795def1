// The list of tasks: one place that names every task, builds its batched environment from its
// config section and a TaskContext, and lists the reward-shaping baseline it trains with (its
// config section's keys: config/task_sections.h).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dppo/config/train_config.h"
#include "dppo/env/vec_env.h"
#include "dppo/tasks/task_interface.h"

namespace dppo {

// The run-wide settings of a config that its task's envs depend on.
TaskContext task_context(const TrainConfig& config);

std::vector<std::string> task_names();
// Both throw std::invalid_argument naming the known tasks for an unknown name.
void check_task(const std::string& name);
std::unique_ptr<VecEnv> make_task(const TrainConfig& config, const TaskOptions& options,
                                  int num_envs);

// What running the task's policy on a robot needs besides the network, as JSON text: for the
// locomotion tasks the joint order, default pose, action scale, PD gains, control rate and the
// observation's layout (tasks/locomotion/deployment.h); "{}" for the other tasks.
std::string deployment_metadata(const TrainConfig& config);

// The reward-shaping baseline a config's task trains with, if any.
std::optional<RewardShapingBaseline> reward_shaping(const TrainConfig& config);

// A task's legged robot, for the protocols that put one in a scene (play, record): whether its
// policy reads the height scan. nullopt for a task without a robot (and for an unknown name).
struct LeggedRobot {
  bool height_scan = false;
};
std::optional<LeggedRobot> legged_robot(const std::string& task);
// The names of the tasks with a legged robot, for error messages.
std::vector<std::string> legged_robot_tasks();

}  // namespace dppo
