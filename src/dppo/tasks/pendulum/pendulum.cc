#include "dppo/tasks/pendulum/pendulum.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dppo {

namespace {
double wrap(double angle) { return std::remainder(angle, 2.0 * std::numbers::pi); }
}  // namespace

EnvSpec PendulumEnv::spec(const PendulumConfig& config) {
  EnvSpec spec{.num_obs = 3,
               .num_actions = 1,
               .beta_column = -1,
               .episode_metrics = {"upright_share"},
               .report_columns = {{"upright_share", "upright"}}};
  spec.max_episode_steps = config.max_steps;
  spec.action_bound = 1.0;  // the torque is clipped to [-1, 1] of its maximum
  return spec;
}

void PendulumEnv::reset(Rng& rng) {
  theta_ = std::uniform_real_distribution<double>(-std::numbers::pi, std::numbers::pi)(rng);
  theta_dot_ = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
  steps_ = upright_steps_ = 0;
}

Env::StepResult PendulumEnv::step(const float* action, Rng&) {
  const auto& c = config_;
  const double a = std::isfinite(action[0]) ? std::clamp<double>(action[0], -1.0, 1.0) : 0.0;
  const double u = a * c.max_torque;
  const double angle = wrap(theta_);
  const double cost = angle * angle + 0.1 * theta_dot_ * theta_dot_ + 0.001 * u * u;
  theta_dot_ += (3.0 * c.gravity / (2.0 * c.length) * std::sin(theta_) +
                 3.0 / (c.mass * c.length * c.length) * u) *
                c.dt;
  theta_dot_ = std::clamp(theta_dot_, -c.max_speed, c.max_speed);
  theta_ += theta_dot_ * c.dt;
  ++steps_;
  upright_steps_ += std::abs(wrap(theta_)) < 0.5;
  return {static_cast<float>(-cost), false, steps_ >= c.max_steps};
}

void PendulumEnv::observe(float* obs) const {
  obs[0] = static_cast<float>(std::cos(theta_));
  obs[1] = static_cast<float>(std::sin(theta_));
  obs[2] = static_cast<float>(theta_dot_);
}

void PendulumEnv::episode_metrics(double* out) const {
  out[0] = static_cast<double>(upright_steps_) / std::max(1, steps_);
}

std::unique_ptr<VecEnv> make_pendulum(const PendulumConfig& config, const TaskContext& context,
                                      const TaskOptions&, int num_envs) {
  return std::make_unique<EnvPool>(
      PendulumEnv::spec(config), [&] { return std::make_unique<PendulumEnv>(config); }, num_envs,
      context.num_threads);
}

}  // namespace dppo
