// The config sections the tasks declare in their folders: their keys and the checks across each
// section's keys. Kept apart from the registry (which builds the envs) so the config system
// compiles without MuJoCo or LibTorch (fuzz/config_fuzz.cc builds it under sanitizers).
#pragma once

#include <string>
#include <vector>

#include "dppo/config/train_config.h"
#include "dppo/util/field.h"

namespace dppo {

std::vector<Field> task_config_fields(TrainConfig& config);
void validate_task_configs(const TrainConfig& config);  // throws ConfigError
// What `section` (a key's first part) is to `task`: its own task section, another task's, or a
// core section (env, ppo, ...).
enum class SectionUse { kOwnTask, kOtherTask, kCore };
SectionUse section_use(const std::string& section, const std::string& task);
std::string own_task_section(const std::string& task);  // "" for a task without one

}  // namespace dppo
