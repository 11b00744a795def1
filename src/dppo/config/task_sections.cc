#include "dppo/config/task_sections.h"

namespace dppo {

namespace {

// A task's config section: its name (the tasks whose names start with it use it), its keys and
// its checks.
struct TaskSection {
  std::string name;
  std::vector<Field> (*fields)(TrainConfig&);
  void (*validate)(const TrainConfig&);
};

const std::vector<TaskSection>& sections() {
  static const std::vector<TaskSection> list = {
      {"risky_bridge", [](TrainConfig& c) { return risky_bridge_fields(c.risky_bridge); },
       [](const TrainConfig& c) { validate_risky_bridge(c.risky_bridge); }},
      {"locomotion", [](TrainConfig& c) { return locomotion_fields(c.locomotion); },
       [](const TrainConfig& c) {
         validate_locomotion(c.locomotion);
         validate_shaping_critic(c.locomotion.rewards, c.policy);
       }},
      {"pendulum", [](TrainConfig& c) { return pendulum_fields(c.pendulum); },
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

SectionUse section_use(const std::string& section, const std::string& task) {
  for (const auto& s : sections()) {
    if (s.name == section) {
      return task.starts_with(s.name) ? SectionUse::kOwnTask : SectionUse::kOtherTask;
    }
  }
  return SectionUse::kCore;
}

std::string own_task_section(const std::string& task) {
  for (const auto& s : sections()) {
    if (task.starts_with(s.name)) return s.name;
  }
  return "";
}

}  // namespace dppo
