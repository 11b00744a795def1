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

// A reward-shaping baseline's reward depends on beta: its critic must see beta (a check across
// two sections, so it is the assembly's).
void validate_shaping_critic(const RewardsConfig& rewards, const PolicyConfig& policy) {
  if (rewards.shaping != RewardShaping::kNone && !policy.critic_sees_beta) {
    throw ConfigError(
        "config: key 'policy.critic_sees_beta': must be true with locomotion.rewards.shaping = " +
        std::string(kRewardShapingNames.name(rewards.shaping)) +
        ": the shaped reward depends on beta, so the value the critic predicts does too");
  }
}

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
