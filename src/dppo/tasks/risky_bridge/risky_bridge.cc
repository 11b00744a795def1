#include "dppo/tasks/risky_bridge/risky_bridge.h"

#include <algorithm>
#include <cmath>

namespace dppo {

EnvSpec RiskyBridgeEnv::spec(const RiskyBridgeConfig& config) {
  EnvSpec spec{.num_obs = 3,
               .num_actions = 2,
               .beta_column = 2,
               .episode_metrics = {"took_bridge", "touched_edge", "fell", "reached_goal"},
               .fall_metric = "fell",
               .report_columns = {{"took_bridge", "bridge_rate"}, {"touched_edge", "edge_rate"}}};
  spec.max_episode_steps = config.max_steps;
  spec.action_bound = 1.0;  // each component is clipped to [-1, 1] of the largest step
  return spec;
}

RiskyBridgeEnv::RiskyBridgeEnv(const RiskyBridgeConfig& config, BetaRange beta_range,
                               const TaskOptions& options)
    : config_(config),
      beta_range_(beta_range),
      options_beta_(options.beta),
      fixed_beta_(options.beta),
      evaluation_(options.evaluation) {}

void RiskyBridgeEnv::reset(Rng& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  x_ = 0.0;
  // training spawns spread across the walkway so that every lateral position keeps being explored
  const double spread = evaluation_ ? config_.start_noise : config_.train_spawn_half_width;
  y_ = std::clamp(config_.start_y + spread * (2.0 * unit(rng) - 1.0), 0.0, config_.walkway_width);
  beta_ = fixed_beta_ ? *fixed_beta_
                      : beta_range_.min + (beta_range_.max - beta_range_.min) * unit(rng);
  steps_ = 0;
  took_bridge_ = touched_edge_ = pushed_ = fell_ = reached_ = false;
}

bool RiskyBridgeEnv::fix_beta(std::optional<double> beta) {
  fixed_beta_ = beta ? beta : options_beta_;
  if (beta) beta_ = *beta;
  return true;
}

bool RiskyBridgeEnv::beside_pit() const {
  return x_ >= config_.pit_x_min && x_ <= config_.pit_x_max;
}

bool RiskyBridgeEnv::on_bridge() const { return beside_pit() && y_ < config_.bridge_width; }

// full speed at the edge, falling to slow_speed at gust_push from it
double RiskyBridgeEnv::speed_factor() const {
  if (!beside_pit()) return 1.0;
  const double distance = std::clamp(y_ / config_.gust_push, 0.0, 1.0);
  const double closeness = 1.0 - std::pow(distance, config_.speed_exponent);
  return config_.slow_speed + (1.0 - config_.slow_speed) * closeness;
}

Env::StepResult RiskyBridgeEnv::step(const float* action, Rng& rng) {
  // move by at most max_step; non-finite actions count as standing still
  double ax = std::isfinite(action[0]) ? std::clamp<double>(action[0], -1, 1) : 0.0;
  double ay = std::isfinite(action[1]) ? std::clamp<double>(action[1], -1, 1) : 0.0;
  const double norm = std::hypot(ax, ay);
  if (norm > 1.0) ax /= norm, ay /= norm;
  const double step = config_.max_step * speed_factor();
  const double x_before = x_;
  x_ = std::clamp(x_ + step * ax, -1.0, config_.goal_x + 1.0);
  // the walkway's inner side is a wall; its edge is a wall too except beside the pit
  y_ = std::min(y_ + step * ay, config_.walkway_width);
  if (!beside_pit()) y_ = std::max(y_, 0.0);
  ++steps_;

  // beside the pit a gust may push the walker toward it. Both numbers are drawn at every step, so
  // the n-th step of an episode meets the same gust whatever the route: policies evaluated with the
  // same seed differ by their behaviour, not by the gusts they happened to draw.
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const bool gust = unit(rng) < config_.gust_probability;
  const double push = config_.gust_push * unit(rng);
  // The route is where the walker goes of its own accord: a walker that keeps 0.9 m from the edge
  // is pushed onto the strip in about 12% of episodes (and a gust lands it there before it can
  // step back), so counting every touch would credit the cautious route with the bridge.
  if (beside_pit() && y_ >= 0.0) {
    touched_edge_ |= on_bridge();
    took_bridge_ |= on_bridge() && !pushed_;
    if (gust) y_ -= push, pushed_ = true;
  }

  StepResult result;
  result.reward = static_cast<float>(config_.progress_reward * (x_ - x_before) - config_.step_cost);
  if (y_ < 0.0) {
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
  out[1] = touched_edge_;
  out[2] = fell_;
  out[3] = reached_;
}

std::unique_ptr<VecEnv> make_risky_bridge(const RiskyBridgeConfig& config,
                                          const TaskContext& context, const TaskOptions& options,
                                          int num_envs) {
  return std::make_unique<EnvPool>(
      RiskyBridgeEnv::spec(config),
      [&] { return std::make_unique<RiskyBridgeEnv>(config, context.beta_range, options); },
      num_envs, context.num_threads);
}

}  // namespace dppo
