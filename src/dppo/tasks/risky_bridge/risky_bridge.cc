#include "dppo/tasks/risky_bridge/risky_bridge.h"

#include <algorithm>
#include <cmath>

namespace dppo {

namespace {
constexpr double kMaxAbsY = 2.5;  // m, side walls of the world
}

EnvSpec RiskyBridgeEnv::spec() { return {3, 2, 2, {"took_bridge", "fell", "reached_goal"}}; }

RiskyBridgeEnv::RiskyBridgeEnv(const RiskyBridgeConfig& config, BetaRange beta_range,
                               std::optional<double> fixed_beta)
    : config_(config), beta_range_(beta_range), fixed_beta_(fixed_beta) {}

void RiskyBridgeEnv::reset(Rng& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  x_ = 0.0;
  y_ = config_.start_noise * (2.0 * unit(rng) - 1.0);
  beta_ = fixed_beta_ ? *fixed_beta_
                      : beta_range_.min + (beta_range_.max - beta_range_.min) * unit(rng);
  steps_ = 0;
  took_bridge_ = fell_ = reached_ = false;
}

bool RiskyBridgeEnv::on_bridge() const {
  return x_ >= config_.pit_x_min && x_ <= config_.pit_x_max &&
         std::abs(y_) < config_.bridge_half_width;
}

bool RiskyBridgeEnv::in_pit() const {
  return x_ >= config_.pit_x_min && x_ <= config_.pit_x_max && !on_bridge() &&
         std::abs(y_) < config_.pit_half_width;
}

bool RiskyBridgeEnv::in_lane() const {
  return x_ >= config_.pit_x_min && x_ <= config_.pit_x_max &&
         std::abs(y_) >= config_.pit_half_width;
}

double RiskyBridgeEnv::distance_to_goal() const { return config_.goal_x - x_; }

Env::StepResult RiskyBridgeEnv::step(const float* action, Rng& rng) {
  // move by at most max_step; non-finite actions count as standing still
  double ax = std::isfinite(action[0]) ? std::clamp<double>(action[0], -1, 1) : 0.0;
  double ay = std::isfinite(action[1]) ? std::clamp<double>(action[1], -1, 1) : 0.0;
  const double norm = std::hypot(ax, ay);
  if (norm > 1.0) ax /= norm, ay /= norm;
  const double before = distance_to_goal();
  const double step = config_.max_step * (in_lane() ? config_.lane_speed : 1.0);
  x_ = std::clamp(x_ + step * ax, -1.0, config_.goal_x + 1.0);
  y_ = std::clamp(y_ + step * ay, -kMaxAbsY, kMaxAbsY);
  ++steps_;

  // a gust may push the walker sideways while on the bridge
  if (on_bridge()) {
    took_bridge_ = true;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    if (unit(rng) < config_.gust_probability) {
      y_ += unit(rng) < 0.5 ? -config_.gust_push : config_.gust_push;
    }
  }

  StepResult result;
  result.reward = static_cast<float>(config_.progress_reward * (before - distance_to_goal()) -
                                     config_.step_cost);
  if (in_pit()) {
    fell_ = true;
    result.reward -= static_cast<float>(config_.fall_penalty);
    result.terminated = true;
  } else if (x_ >= config_.goal_x) {
    reached_ = true;
    result.reward += static_cast<float>(config_.goal_reward);
    result.terminated = true;
  }
  result.timed_out = !result.terminated && steps_ >= config_.max_steps;
  return result;
}

void RiskyBridgeEnv::observe(float* obs) const {
  obs[0] = static_cast<float>(x_);
  obs[1] = static_cast<float>(y_);
  obs[2] = static_cast<float>(beta_);
}

void RiskyBridgeEnv::episode_metrics(double* out) const {
  out[0] = took_bridge_;
  out[1] = fell_;
  out[2] = reached_;
}

std::unique_ptr<VecEnv> make_risky_bridge(const TrainConfig& config, const TaskOptions& options,
                                          int num_envs) {
  const BetaRange range = beta_range(config);
  const auto& task = config.risky_bridge;
  return std::make_unique<EnvPool>(
      RiskyBridgeEnv::spec(),
      [&] { return std::make_unique<RiskyBridgeEnv>(task, range, options.beta); }, num_envs,
      config.env.num_threads);
}

}  // namespace dppo
