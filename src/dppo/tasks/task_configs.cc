#include "dppo/tasks/task_configs.h"

namespace dppo {

namespace {

// A task's config section: its keys and its checks.
struct TaskSection {
  std::vector<Field> (*fields)(TrainConfig&);
  void (*validate)(const TrainConfig&);
};

const std::vector<TaskSection>& sections() {
  static const std::vector<TaskSection> list = {
      {[](TrainConfig& c) { return risky_bridge_fields(c.risky_bridge); },
       [](const TrainConfig& c) { validate_risky_bridge(c.risky_bridge); }},
      {[](TrainConfig& c) { return locomotion_fields(c.locomotion); },
       [](const TrainConfig& c) {
         validate_locomotion(c.locomotion);
         validate_shaping_critic(c.locomotion.rewards, c.policy);
       }},
      {[](TrainConfig& c) { return pendulum_fields(c.pendulum); },
       [](const TrainConfig& c) { validate_pendulum(c.pendulum); }},
  };
  return list;
}

}  // namespace

std::vector<Field> task_config_fields(TrainConfig& config) {
  std::vector<Field> all;
  for (const auto& section : sections()) {
    for (auto& f : section.fields(config)) all.push_back(std::move(f));
  }
  return all;
}

void validate_task_configs(const TrainConfig& config) {
  for (const auto& section : sections()) section.validate(config);
}

}  // namespace dppo
