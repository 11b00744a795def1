#include "dppo/tasks/registry.h"

#include <stdexcept>

#include "dppo/tasks/risky_bridge/risky_bridge.h"

namespace dppo {

namespace {

struct TaskEntry {
  std::string name;
  std::unique_ptr<VecEnv> (*make)(const TrainConfig&, const TaskOptions&, int);
};

const std::vector<TaskEntry>& tasks() {
  static const std::vector<TaskEntry> list = {
      {"risky_bridge", &make_risky_bridge},
  };
  return list;
}

}  // namespace

std::vector<std::string> task_names() {
  std::vector<std::string> names;
  for (const auto& t : tasks()) names.push_back(t.name);
  return names;
}

bool is_task(const std::string& name) {
  for (const auto& t : tasks()) {
    if (t.name == name) return true;
  }
  return false;
}

std::unique_ptr<VecEnv> make_task(const TrainConfig& config, const TaskOptions& options,
                                  int num_envs) {
  for (const auto& t : tasks()) {
    if (t.name == config.task) return t.make(config, options, num_envs);
  }
  std::string known;
  for (const auto& n : task_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown task '" + config.task + "' (known tasks: " + known + ")");
}

}  // namespace dppo
