// Reading and writing TrainConfig as TOML, with errors that name the file, the key and what was
// expected. Every key, its type, range and meaning is declared once, in config_file.cc.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "dppo/config/train_config.h"
#include "dppo/util/field.h"

namespace dppo {

// Applies the keys of a TOML file to `config`; unknown keys, wrong types and out-of-range values
// throw ConfigError naming `path` and the key. A top-level `base = "file.toml"` (relative to the
// file) is applied first: a variant is its differences from a base config.
void apply_config_file(TrainConfig& config, const std::string& path);
// The same for TOML text; `source` names it in errors.
void apply_config_text(TrainConfig& config, std::string_view text, const std::string& source);
// A run's saved config (its config.toml, or the copy a checkpoint embeds) read back. A saved
// config holds every key that existed when it was written, so a key added since takes the value
// that was in effect before it existed, not today's default: locomotion.robot = anymal_c_like.
TrainConfig saved_config_defaults();
TrainConfig read_saved_config(const std::string& path);
TrainConfig read_saved_config_text(std::string_view text, const std::string& source);
// One `key=value` override (value in TOML syntax; a bare word is taken as a string).
void apply_override(TrainConfig& config, std::string_view assignment);
// An override of the world a trained policy of `task` runs in (eval, stepup, play, ...): the
// task's own section and env.* only, since every other key (ppo.*, policy.*, ...) changes
// nothing there; throws ConfigError naming the key.
void check_world_override(std::string_view assignment, const std::string& task);
// Cross-key checks (for example the beta range against the metric); throws ConfigError.
void validate(const TrainConfig& config);

// The keys of the core sections (config/core_fields.cc); tasks declare theirs in their folders.
std::vector<Field> core_fields(TrainConfig& c);

// The config as TOML, each key with its description; reads back to the same config. By default
// without the sections its task and algorithm do not use (other tasks', sac under PPO; ppo stays:
// its gamma is every algorithm's discount in evaluations): a run's config.toml and `dppo config`
// hold what matters to the run.
enum class TomlSections { kUsed, kAll };
std::string to_toml(const TrainConfig& config, TomlSections sections = TomlSections::kUsed);

}  // namespace dppo
