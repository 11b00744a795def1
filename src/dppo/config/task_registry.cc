#include "dppo/config/task_registry.h"

#include <stdexcept>

#include "dppo/tasks/locomotion/deployment.h"
#include "dppo/tasks/locomotion/locomotion_env.h"
#include "dppo/tasks/pendulum/pendulum.h"
#include "dppo/tasks/risky_bridge/risky_bridge.h"
#include "dppo/util/join.h"

namespace dppo {

namespace {

struct TaskEntry {
  std::string name;
  std::unique_ptr<VecEnv> (*make)(const TrainConfig&, const TaskOptions&, int);
  // the task's reward-shaping baseline, if it has any (nullptr: never)
  std::optional<RewardShapingBaseline> (*shaping)(const TrainConfig&) = nullptr;
  // what a robot needs besides the network (nullptr: nothing)
  Json (*deployment)(const TrainConfig&) = nullptr;
  std::optional<LeggedRobot> robot = std::nullopt;
};

std::optional<RewardShapingBaseline> shaping_of_locomotion(const TrainConfig& config) {
  return locomotion_shaping(config.locomotion.rewards);
}

Json flat_deployment(const TrainConfig& config) {
  return locomotion_deployment(config.locomotion, false);
}
Json rough_deployment(const TrainConfig& config) {
  return locomotion_deployment(config.locomotion, true);
}

// A task's envs from the config: its own section and the run-wide context.
template <auto Section, auto Make>
std::unique_ptr<VecEnv> make_from(const TrainConfig& config, const TaskOptions& options,
                                  int num_envs) {
  return Make(config.*Section, task_context(config), options, num_envs);
}

const std::vector<TaskEntry>& tasks() {
  static const std::vector<TaskEntry> list = {
      {"risky_bridge", &make_from<&TrainConfig::risky_bridge, &make_risky_bridge>},
      {"locomotion_flat", &make_from<&TrainConfig::locomotion, &make_locomotion_flat>,
       &shaping_of_locomotion, &flat_deployment, LeggedRobot{.height_scan = false}},
      {"locomotion_rough", &make_from<&TrainConfig::locomotion, &make_locomotion_rough>,
       &shaping_of_locomotion, &rough_deployment, LeggedRobot{.height_scan = true}},
      {"pendulum", &make_from<&TrainConfig::pendulum, &make_pendulum>},
  };
  return list;
}

}  // namespace

TaskContext task_context(const TrainConfig& config) {
  return {.seed = config.seed,
          .beta_range = config.risk.range(),
          .num_threads = config.env.num_threads};
}

std::vector<std::string> task_names() {
  std::vector<std::string> names;
  for (const auto& t : tasks()) names.push_back(t.name);
  return names;
}

namespace {
const TaskEntry* lookup(const std::string& name) {
  for (const auto& t : tasks()) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

const TaskEntry& find_task(const std::string& name) {
  if (const TaskEntry* task = lookup(name)) return *task;
  throw std::invalid_argument("unknown task '" + name + "' (known tasks: " + join(task_names()) +
                              ")");
}
}  // namespace

void check_task(const std::string& name) { find_task(name); }

std::optional<RewardShapingBaseline> reward_shaping(const TrainConfig& config) {
  const TaskEntry& task = find_task(config.task);
  return task.shaping ? task.shaping(config) : std::nullopt;
}

std::string deployment_metadata(const TrainConfig& config) {
  const TaskEntry& task = find_task(config.task);
  return task.deployment ? task.deployment(config).dump() : "{}";
}

std::optional<LeggedRobot> legged_robot(const std::string& task) {
  const TaskEntry* entry = lookup(task);
  return entry ? entry->robot : std::nullopt;
}

std::vector<std::string> legged_robot_tasks() {
  std::vector<std::string> names;
  for (const auto& t : tasks()) {
    if (t.robot) names.push_back(t.name);
  }
  return names;
}

std::unique_ptr<VecEnv> make_task(const TrainConfig& config, const TaskOptions& options,
                                  int num_envs) {
  return find_task(config.task).make(config, options, num_envs);
}

}  // namespace dppo
