#include "dppo/config/config_file.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <variant>
#include <vector>

#include "dppo/algo/algorithm_traits.h"
#include "dppo/config/task_sections.h"
#include "dppo/config/toml_guard.h"
#include "dppo/util/edit_distance.h"
#include "dppo/util/files.h"
#include "dppo/util/join.h"

namespace dppo {

namespace {

// Every configurable key: the core sections and each task's section.
std::vector<Field> fields(TrainConfig& c) {
  std::vector<Field> all = core_fields(c);
  for (auto& f : task_config_fields(c)) all.push_back(std::move(f));
  return all;
}

// "FILE:LINE: key 'k': " (the line where the file has it; --set has none)
std::string error_prefix(const std::string& source, const std::string& key, int line = 0) {
  std::string prefix = source;
  if (line > 0 && source != "--set") prefix.append(":").append(std::to_string(line));
  return prefix.append(": key '").append(key).append("': ");
}

std::string unknown_key_message(const std::vector<Field>& all, const std::string& key) {
  const Field* best = nullptr;
  size_t best_distance = 4;
  for (const auto& f : all) {
    const size_t d = edit_distance(f.key, key);
    if (d < best_distance) best = &f, best_distance = d;
  }
  std::string message = "unknown key";
  if (best) message += " (did you mean '" + best->key + "'?)";
  return message + "; `dppo config` lists every key";
}

double number_of(const toml::node& node, bool integer, const std::string& where) {
  if (integer && !node.is_integer()) throw ConfigError(where + "expected an integer");
  if (!node.is_number()) throw ConfigError(where + "expected a number");
  return node.is_integer() ? static_cast<double>(*node.value<int64_t>()) : *node.value<double>();
}

double checked_number(const toml::node& node, const Field& f, bool integer,
                      const std::string& where) {
  const double x = number_of(node, integer, where);
  if (!(x >= f.min && x <= f.max)) {
    std::ostringstream message;
    message << where << "value " << x << " is out of range [" << f.min << ", " << f.max << "]";
    throw ConfigError(message.str());
  }
  return x;
}

template <typename T>
std::vector<T> checked_list(const toml::node& node, const Field& f, const std::string& where) {
  const auto* array = node.as_array();
  if (!array) throw ConfigError(where + "expected a list of numbers");
  std::vector<T> out;
  for (const auto& element : *array) {
    out.push_back(static_cast<T>(checked_number(element, f, std::is_integral_v<T>, where)));
  }
  return out;
}

// a string, one of the field's choices where it has any
std::string checked_choice(const toml::node& node, const Field& f, const std::string& where) {
  if (!node.is_string()) throw ConfigError(where + "expected a string");
  const std::string value = *node.value<std::string>();
  if (!f.choices.empty() &&
      std::find(f.choices.begin(), f.choices.end(), value) == f.choices.end()) {
    throw ConfigError(where + "'" + value + "' is not one of: " + join(f.choices));
  }
  return value;
}

void assign(const Field& f, const toml::node& node, const std::string& where) {
  std::visit(
      [&](auto target) {
        using T = std::remove_pointer_t<decltype(target)>;
        if constexpr (std::is_same_v<T, bool>) {
          if (!node.is_boolean()) throw ConfigError(where + "expected true or false");
          *target = *node.value<bool>();
        } else if constexpr (std::is_same_v<T, std::string>) {
          *target = checked_choice(node, f, where);
        } else if constexpr (std::is_same_v<T, ChoiceRef>) {
          target.set(checked_choice(node, f, where));
        } else if constexpr (std::is_same_v<T, std::vector<int>>) {
          *target = checked_list<int>(node, f, where);
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          *target = checked_list<double>(node, f, where);
        } else {
          *target = static_cast<T>(checked_number(node, f, std::is_integral_v<T>, where));
        }
      },
      f.ref);
}

void apply_table(std::vector<Field>& all, const toml::table& table, const std::string& prefix,
                 const std::string& source) {
  for (const auto& [name, node] : table) {
    const std::string key =
        prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    const auto field = std::find_if(all.begin(), all.end(), [&](auto& f) { return f.key == key; });
    if (field == all.end() && node.is_table()) {
      apply_table(all, *node.as_table(), key, source);
      continue;
    }
    const int line = static_cast<int>(node.source().begin.line);
    if (field == all.end()) {
      throw ConfigError(error_prefix(source, key, line) + unknown_key_message(all, key));
    }
    assign(*field, node, error_prefix(source, key, line));
  }
}

// A TOML basic string of any text. toml++'s own formatter may choose a multi-line literal
// string, which cannot hold three quotes in a row and then does not read back (found by
// fuzz/config_fuzz.cc: a config.toml a resume could not read).
std::string toml_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\u%04x", static_cast<unsigned char>(c));
      out += escape;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

void format_value(std::ostream& out, const FieldRef& ref) {
  std::visit(
      [&](auto value) {
        using T = std::remove_pointer_t<decltype(value)>;
        if constexpr (std::is_same_v<T, ChoiceRef>) {
          out << toml_string(value.get());
        } else if constexpr (std::is_same_v<T, bool>) {
          out << (*value ? "true" : "false");
        } else if constexpr (std::is_same_v<T, std::string>) {
          out << toml_string(*value);
        } else if constexpr (std::is_same_v<T, double>) {
          out << toml::value<double>(*value);
        } else if constexpr (std::is_same_v<T, std::vector<int>> ||
                             std::is_same_v<T, std::vector<double>>) {
          out << "[";
          for (size_t i = 0; i < value->size(); ++i) {
            out << (i ? ", " : "");
            if constexpr (std::is_same_v<T, std::vector<int>>) {
              out << (*value)[i];
            } else {
              out << toml::value<double>((*value)[i]);
            }
          }
          out << "]";
        } else {
          out << *value;
        }
      },
      ref);
}

}  // namespace

void apply_config_text(TrainConfig& config, std::string_view text, const std::string& source) {
  auto all = fields(config);
  apply_table(all, parse_toml(text, source), "", source);
}

namespace {

// The files a `base` names: one path or a list of paths, each relative to the file.
std::vector<std::filesystem::path> base_files(const toml::node& base,
                                              const std::filesystem::path& path) {
  const std::string expected =
      path.string() +
      ": key 'base': expected the path of a config file or a list of "
      "them (e.g. [\"../locomotion_rough.toml\", \"../methods/ppo.toml\"])";
  std::vector<std::filesystem::path> files;
  if (const auto* one = base.as_string()) {
    files.push_back(path.parent_path() / one->get());
  } else if (const auto* list = base.as_array()) {
    for (const auto& entry : *list) {
      if (!entry.is_string()) throw ConfigError(expected);
      files.push_back(path.parent_path() / *entry.value<std::string>());
    }
  }
  if (files.empty()) throw ConfigError(expected);
  return files;
}

// A file's `base` (one file or a list, relative to the file) is applied first, in order, then
// the file's keys: a method's file and a terrain's compose without a twin per terrain.
void apply_config_file(TrainConfig& config, const std::filesystem::path& path, int depth) {
  if (depth > 8) throw ConfigError(path.string() + ": key 'base': more than 8 nested bases");
  std::string text;
  try {  // a regular file of at most 1 MB: never a FIFO that blocks or /dev/zero that never ends
    text = read_regular_file(path, kMaxConfigBytes);
  } catch (const std::runtime_error& e) {
    throw ConfigError(e.what());
  }
  toml::table table = parse_toml(text, path.string());
  if (const auto* base = table.get("base")) {
    for (const auto& file : base_files(*base, path)) apply_config_file(config, file, depth + 1);
    table.erase("base");
  }
  auto all = fields(config);
  apply_table(all, table, "", path.string());
}

}  // namespace

void apply_config_file(TrainConfig& config, const std::string& path) {
  apply_config_file(config, std::filesystem::path(path), 0);
}

TrainConfig saved_config_defaults() {
  TrainConfig config;
  config.locomotion.robot = "anymal_c_like";  // the only robot before the key existed
  return config;
}

TrainConfig read_saved_config(const std::string& path) {
  TrainConfig config = saved_config_defaults();
  apply_config_file(config, path);
  return config;
}

TrainConfig read_saved_config_text(std::string_view text, const std::string& source) {
  TrainConfig config = saved_config_defaults();
  apply_config_text(config, text, source);
  return config;
}

namespace {
bool is_toml(const std::string& text) {
  try {
    (void)parse_toml(text, "--set");
    return true;
  } catch (const ConfigError&) {
    return false;
  }
}
}  // namespace

void check_world_override(std::string_view assignment, const std::string& task) {
  const std::string key(assignment.substr(0, assignment.find('=')));
  const std::string section = key.substr(0, key.find('.'));
  if (section_use(section, task) == SectionUse::kOwnTask || section == "env") return;
  throw ConfigError("--set " + key +
                    ": cannot change the simulated world, and the trained policy is loaded as it "
                    "is; a command that runs a policy takes the keys of its task's section (" +
                    own_task_section(task) + ".*) and env.*");
}

void apply_override(TrainConfig& config, std::string_view assignment) {
  const auto equals = assignment.find('=');
  if (equals == std::string_view::npos || equals == 0) {
    throw ConfigError("--set '" + std::string(assignment) + "': expected key=value");
  }
  const std::string key(assignment.substr(0, equals));
  const std::string value(assignment.substr(equals + 1));
  std::string text = key + " = " + value;
  if (!is_toml(text)) {  // a bare word such as cvar is a string
    std::ostringstream quoted;
    quoted << key << " = " << toml_string(value);
    text = quoted.str();
  }
  apply_config_text(config, text, "--set");
}

namespace {

// The critic kind an algorithm needs (SAC an expected Q, DSAC a quantile one), and a replay
// buffer that holds a batch.
void validate_algorithm(const TrainConfig& config) {
  const AlgorithmTraits& traits = algorithm_traits(config.algorithm);
  if (traits.critic && *traits.critic != config.critic.kind) {
    throw ConfigError(std::string("config: key 'critic.kind': algorithm = \"") +
                      std::string(kAlgorithmNames.name(config.algorithm)) +
                      "\" needs critic.kind = \"" +
                      std::string(kCriticKindNames.name(*traits.critic)) + "\"");
  }
  if (traits.off_policy && config.sac.batch_size > config.sac.replay_size) {
    throw ConfigError("config: key 'sac.batch_size': larger than sac.replay_size");
  }
}

}  // namespace

void validate(const TrainConfig& config) {
  const RiskMetric metric = config.risk.metric;
  const auto& range = config.risk.beta_range;
  if (!range.empty() && range.size() != 2) {
    throw ConfigError("config: key 'risk.beta_range': expected [min, max] or []");
  }
  const BetaRange beta = config.risk.range();
  const BetaRange valid = valid_range(metric);
  if (!std::isfinite(beta.min) || !std::isfinite(beta.max) || beta.min > beta.max ||
      beta.min < valid.min || beta.max > valid.max) {
    std::ostringstream message;
    message << "config: key 'risk.beta_range': [" << beta.min << ", " << beta.max
            << "] is not a valid range for " << sign_convention(metric);
    throw ConfigError(message.str());
  }
  const long samples = static_cast<long>(config.env.num_envs) * config.runner.steps_per_env;
  if (!algorithm_traits(config.algorithm).off_policy && config.ppo.minibatches > samples) {
    throw ConfigError("config: key 'ppo.minibatches': " + std::to_string(config.ppo.minibatches) +
                      " minibatches of a rollout of " + std::to_string(samples) +
                      " samples (env.num_envs x runner.steps_per_env) would leave some empty: at "
                      "most " +
                      std::to_string(samples));
  }
  validate_algorithm(config);
  validate_task_configs(config);
}

namespace {

// " (one of: a, b)" for a key with choices its doc does not all name already
std::string choices_note(const Field& f) {
  const bool named = std::all_of(f.choices.begin(), f.choices.end(), [&](const std::string& c) {
    return f.doc.find(c) != std::string::npos;
  });
  if (named) return "";
  std::string note = " (one of: ";
  for (size_t i = 0; i < f.choices.size(); ++i) {
    note += (i ? ", " : "") + (f.choices[i].empty() ? std::string("''") : f.choices[i]);
  }
  return note + ")";
}

}  // namespace

std::string to_toml(const TrainConfig& config, TomlSections sections) {
  TrainConfig copy = config;
  std::ostringstream out;
  std::string section;
  // an on-policy algorithm reads [ppo], an off-policy one [sac] (algorithm_traits.h)
  const bool off_policy = algorithm_traits(config.algorithm).off_policy;
  const auto unused = [&](const std::string& table) {
    return sections == TomlSections::kUsed &&
           (section_use(table, config.task) == SectionUse::kOtherTask ||
            table == (off_policy ? "ppo" : "sac"));
  };
  for (const auto& f : fields(copy)) {
    const auto dot = f.key.find('.');
    const std::string table = dot == std::string::npos ? "" : f.key.substr(0, dot);
    if (unused(table)) continue;
    if (table != section) out << "\n[" << table << "]\n", section = table;
    out << "# " << f.doc << choices_note(f) << "\n"
        << f.key.substr(dot == std::string::npos ? 0 : dot + 1) << " = ";
    format_value(out, f.ref);
    out << "\n";
  }
  return out.str();
}

}  // namespace dppo
