#include "dppo/tasks/locomotion/commands.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dppo/tasks/locomotion/uniform.h"

namespace dppo {

void RobotCommand::resample(const CommandsConfig& c, BetaRange betas,
                            const std::optional<double>& fixed_beta, bool evaluation, Rng& rng) {
  beta = fixed_beta ? *fixed_beta : uniform(rng, betas.min, betas.max);
  if (evaluation) {
    velocity = {c.eval_lin_vel_x, 0.0, 0.0};
    heading_mode = false;
    return;
  }
  velocity[0] = uniform(rng, c.lin_vel_x[0], c.lin_vel_x[1]);
  velocity[1] = uniform(rng, c.lin_vel_y[0], c.lin_vel_y[1]);
  if (std::hypot(velocity[0], velocity[1]) <= c.min_speed) velocity[0] = velocity[1] = 0.0;
  heading = uniform(rng, c.heading[0], c.heading[1]);
  heading_mode = true;
}

void RobotCommand::set(double vx, double vy, double yaw_rate) {
  velocity = {vx, vy, yaw_rate};
  heading_mode = false;
}

void RobotCommand::follow_heading(double yaw, const CommandsConfig& c) {
  if (!heading_mode) return;
  const double error = std::remainder(heading - yaw, 2.0 * std::numbers::pi);
  velocity[2] = std::clamp(c.heading_gain * error, -c.max_yaw_rate, c.max_yaw_rate);
}

}  // namespace dppo
