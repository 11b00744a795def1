#include "dppo/config/config_file.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <variant>
#include <vector>

#include "dppo/config/config_fields.h"

namespace dppo {

namespace {

// The one list of configurable keys.
std::vector<Field> fields(TrainConfig& c) {
  auto& rb = c.risky_bridge;
  std::vector<Field> all = {
      {"task", &c.task, "task to train (see `dppo train --help` for the list)"},
      {"seed", &c.seed, "seed of every random generator of the run", 0, 1e18},
      {"env.num_envs", &c.env.num_envs, "parallel environment instances", 1, 1 << 20},
      {"env.num_threads", &c.env.num_threads, "env stepping threads, 0 = all cores", 0, 256},
      {"risk.metric",
       &c.risk.metric,
       "risk metric applied to the value distribution in GAE",
       -kInf,
       kInf,
       {"neutral", "wang", "cvar", "var"}},
      {"risk.beta_range", &c.risk.beta_range,
       "[min, max] of the beta sampled per env; [] = the metric's default"},
      {"policy.actor_hidden", &c.policy.actor_hidden, "actor MLP hidden sizes", 1, 1 << 16},
      {"policy.critic_hidden", &c.policy.critic_hidden, "critic MLP hidden sizes", 1, 1 << 16},
      {"policy.activation",
       &c.policy.activation,
       "hidden activation",
       -kInf,
       kInf,
       {"elu", "relu", "tanh"}},
      {"policy.init_noise_std", &c.policy.init_noise_std, "initial action std", 1e-6, 100},
      {"policy.min_noise_std", &c.policy.min_noise_std, "lower clamp of the action std", 0, 100},
      {"policy.normalize_observations", &c.policy.normalize_observations,
       "empirical observation normalisation"},
      {"policy.critic_sees_beta", &c.policy.critic_sees_beta,
       "feed beta to the critic too (the paper does not)"},
      {"critic.kind",
       &c.critic.kind,
       "expected = PPO, quantile = DPPO",
       -kInf,
       kInf,
       {"expected", "quantile"}},
      {"critic.num_quantiles", &c.critic.num_quantiles, "quantiles N of the critic", 1, 10000},
      {"critic.loss",
       &c.critic.loss,
       "distributional critic loss",
       -kInf,
       kInf,
       {"energy", "quantile_huber", "quantile_l1"}},
      {"critic.energy_samples", &c.critic.energy_samples,
       "energy loss: 0 = exact over all samples, > 0 = resample this many", 0, 100000},
      {"critic.huber_kappa", &c.critic.huber_kappa, "quantile Huber threshold", 1e-9, 1e9},
      {"critic.sr_lambda", &c.critic.sr_lambda, "SR(lambda): 0 = 1-step, 1 = N-step targets", 0, 1},
      {"ppo.epochs", &c.ppo.epochs, "passes over each rollout", 1, 1000},
      {"ppo.minibatches", &c.ppo.minibatches, "minibatches per epoch", 1, 100000},
      {"ppo.clip", &c.ppo.clip, "surrogate clip epsilon", 0, 10},
      {"ppo.entropy_coef", &c.ppo.entropy_coef, "entropy bonus coefficient", 0, 100},
      {"ppo.value_coef", &c.ppo.value_coef, "value loss coefficient", 0, 1e6},
      {"ppo.clip_value_loss", &c.ppo.clip_value_loss, "clipped value loss (expected critic)"},
      {"ppo.max_grad_norm", &c.ppo.max_grad_norm, "gradient norm clip", 0, 1e9},
      {"ppo.learning_rate", &c.ppo.learning_rate, "Adam learning rate (initial)", 1e-9, 1},
      {"ppo.schedule",
       &c.ppo.schedule,
       "learning-rate schedule",
       -kInf,
       kInf,
       {"adaptive", "fixed"}},
      {"ppo.desired_kl", &c.ppo.desired_kl, "KL target of the adaptive schedule", 1e-9, 10},
      {"ppo.gamma", &c.ppo.gamma, "discount factor", 0, 1},
      {"ppo.lambda", &c.ppo.lambda, "GAE lambda", 0, 1},
      {"ppo.normalize_advantages", &c.ppo.normalize_advantages, "advantages to mean 0, std 1"},
      {"runner.iterations", &c.runner.iterations, "training iterations", 0, 1e9},
      {"runner.steps_per_env", &c.runner.steps_per_env, "rollout length per iteration", 1, 1e6},
      {"runner.save_interval", &c.runner.save_interval, "iterations between numbered checkpoints",
       1, 1e9},
      {"runner.torch_threads", &c.runner.torch_threads, "LibTorch threads, 0 = all cores", 0, 256},
      {"risky_bridge.goal_x", &rb.goal_x, "m, the goal line x = goal_x", 0.1, 1000},
      {"risky_bridge.pit_x_min", &rb.pit_x_min, "m, start of the pit beside the walkway", 0, 1000},
      {"risky_bridge.pit_x_max", &rb.pit_x_max, "m, end of the pit", 0, 1000},
      {"risky_bridge.walkway_width", &rb.walkway_width, "m, walkable y in [0, width]", 0.1, 1000},
      {"risky_bridge.bridge_width", &rb.bridge_width, "m, the fast strip along the edge", 0, 1000},
      {"risky_bridge.max_step", &rb.max_step, "m, largest move per step", 1e-3, 100},
      {"risky_bridge.slow_speed", &rb.slow_speed, "speed factor far from the edge", 0.01, 1},
      {"risky_bridge.gust_probability", &rb.gust_probability, "gust chance per step beside the pit",
       0, 1},
      {"risky_bridge.gust_push", &rb.gust_push, "m, largest push of a gust toward the pit", 1e-3,
       100},
      {"risky_bridge.start_y", &rb.start_y, "m, start position in y", 0, 1000},
      {"risky_bridge.start_noise", &rb.start_noise, "m, start offset range in y (evaluation)", 0,
       100},
      {"risky_bridge.train_spawn_half_width", &rb.train_spawn_half_width,
       "m, start offset range in y while training", 0, 100},
      {"risky_bridge.progress_reward", &rb.progress_reward, "reward per m gained", -1e6, 1e6},
      {"risky_bridge.step_cost", &rb.step_cost, "cost per step", -1e6, 1e6},
      {"risky_bridge.goal_reward", &rb.goal_reward, "reward at the goal", -1e6, 1e6},
      {"risky_bridge.fall_penalty", &rb.fall_penalty, "penalty for falling", -1e6, 1e6},
      {"risky_bridge.max_steps", &rb.max_steps, "steps before timeout", 1, 1e6},
  };
  for (auto& f : locomotion_fields(c.locomotion)) all.push_back(std::move(f));
  return all;
}

std::string error_prefix(const std::string& source, const std::string& key) {
  return source + ": key '" + key + "': ";
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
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

void assign(const Field& f, const toml::node& node, const std::string& where) {
  std::visit(
      [&](auto* target) {
        using T = std::remove_pointer_t<decltype(target)>;
        if constexpr (std::is_same_v<T, bool>) {
          if (!node.is_boolean()) throw ConfigError(where + "expected true or false");
          *target = *node.value<bool>();
        } else if constexpr (std::is_same_v<T, std::string>) {
          if (!node.is_string()) throw ConfigError(where + "expected a string");
          const std::string value = *node.value<std::string>();
          if (!f.choices.empty() &&
              std::find(f.choices.begin(), f.choices.end(), value) == f.choices.end()) {
            std::string list;
            for (const auto& c : f.choices) list += (list.empty() ? "" : ", ") + c;
            throw ConfigError(where + "'" + value + "' is not one of: " + list);
          }
          *target = value;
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
    if (field == all.end()) {
      throw ConfigError(error_prefix(source, key) + unknown_key_message(all, key));
    }
    assign(*field, node, error_prefix(source, key));
  }
}

toml::table parse(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream message;
    message << source << ":" << e.source().begin.line << ": invalid TOML: " << e.description();
    throw ConfigError(message.str());
  }
}

void format_value(std::ostream& out, const FieldRef& ref) {
  std::visit(
      [&](auto* value) {
        using T = std::remove_pointer_t<decltype(value)>;
        if constexpr (std::is_same_v<T, bool>) {
          out << (*value ? "true" : "false");
        } else if constexpr (std::is_same_v<T, std::string>) {
          out << toml::value<std::string>(*value);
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

void check_range_pair(const std::vector<double>& range, const std::string& key) {
  if (range.size() != 2 || range[0] > range[1]) {
    throw ConfigError("config: key '" + key + "': expected [min, max] with min <= max");
  }
}

void validate_locomotion(const LocomotionConfig& c) {
  check_range_pair(c.commands.lin_vel_x, "locomotion.commands.lin_vel_x");
  check_range_pair(c.commands.lin_vel_y, "locomotion.commands.lin_vel_y");
  check_range_pair(c.commands.heading, "locomotion.commands.heading");
  check_range_pair(c.domain_rand.friction, "locomotion.domain_rand.friction");
  check_range_pair(c.domain_rand.added_mass, "locomotion.domain_rand.added_mass");
  double total = 0;
  for (double p : c.terrain.proportions) total += p;
  if (c.terrain.proportions.size() != 8 || total <= 0) {
    throw ConfigError(
        "config: key 'locomotion.terrain.proportions': expected 8 non-negative shares with a "
        "positive sum");
  }
  if (c.control.actuator == "network" && c.control.actuator_network.empty()) {
    throw ConfigError(
        "config: key 'locomotion.control.actuator_network': required when "
        "locomotion.control.actuator = network");
  }
}

}  // namespace

void apply_config_text(TrainConfig& config, std::string_view text, const std::string& source) {
  auto all = fields(config);
  apply_table(all, parse(text, source), "", source);
}

void apply_config_file(TrainConfig& config, const std::string& path) {
  std::ifstream file(path);
  if (!file) throw ConfigError(path + ": cannot open config file");
  std::stringstream text;
  text << file.rdbuf();
  apply_config_text(config, text.str(), path);
}

void apply_override(TrainConfig& config, std::string_view assignment) {
  const auto equals = assignment.find('=');
  if (equals == std::string_view::npos || equals == 0) {
    throw ConfigError("--set '" + std::string(assignment) + "': expected key=value");
  }
  const std::string key(assignment.substr(0, equals));
  const std::string value(assignment.substr(equals + 1));
  std::string text = key + " = " + value;
  // a bare word such as cvar is a string
  try {
    (void)toml::parse(text);
  } catch (const toml::parse_error&) {
    std::ostringstream quoted;
    quoted << key << " = " << toml::value<std::string>(value);
    text = quoted.str();
  }
  apply_config_text(config, text, "--set");
}

void validate(const TrainConfig& config) {
  const RiskMetric metric = risk_metric(config);
  const auto& range = config.risk.beta_range;
  if (!range.empty() && range.size() != 2) {
    throw ConfigError("config: key 'risk.beta_range': expected [min, max] or []");
  }
  const BetaRange beta = beta_range(config);
  const BetaRange valid = valid_range(metric);
  if (beta.min > beta.max || beta.min < valid.min || beta.max > valid.max) {
    std::ostringstream message;
    message << "config: key 'risk.beta_range': [" << beta.min << ", " << beta.max
            << "] is not a valid range for " << sign_convention(metric);
    throw ConfigError(message.str());
  }
  if (config.risky_bridge.pit_x_max <= config.risky_bridge.pit_x_min) {
    throw ConfigError("config: key 'risky_bridge.pit_x_max': must exceed risky_bridge.pit_x_min");
  }
  validate_locomotion(config.locomotion);
}

std::string to_toml(const TrainConfig& config) {
  TrainConfig copy = config;
  std::ostringstream out;
  std::string section;
  for (const auto& f : fields(copy)) {
    const auto dot = f.key.find('.');
    const std::string table = dot == std::string::npos ? "" : f.key.substr(0, dot);
    if (table != section) out << "\n[" << table << "]\n", section = table;
    out << "# " << f.doc << "\n" << f.key.substr(dot == std::string::npos ? 0 : dot + 1) << " = ";
    format_value(out, f.ref);
    out << "\n";
  }
  return out.str();
}

}  // namespace dppo
