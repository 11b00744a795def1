// The command of one robot: base velocity (vx, vy, yaw rate) or a heading that becomes a yaw
// rate, and beta, resampled together on a schedule while training and fixed in evaluation.
#pragma once

#include <array>
#include <optional>

#include "dppo/env/vec_env.h"
#include "dppo/risk/distortion.h"
#include "dppo/tasks/locomotion/locomotion_config.h"

namespace dppo {

struct RobotCommand {
  std::array<double, 3> velocity{};  // vx, vy (m/s), yaw rate (rad/s), base frame
  double heading = 0;                // rad, followed while heading_mode
  bool heading_mode = true;
  double beta = 0;

  // legged_gym's sampling: vx, vy and a heading from their ranges, small speeds zeroed; beta
  // uniform over `betas` unless fixed. Evaluation: fixed_forward m/s straight on, no heading.
  void resample(const CommandsConfig& c, BetaRange betas, const std::optional<double>& fixed_beta,
                bool evaluation, Rng& rng);
  // An operator's command: a yaw rate instead of a heading.
  void set(double vx, double vy, double yaw_rate);
  // In heading mode the yaw rate steers toward the heading: clip(gain * error, +-max).
  void follow_heading(double yaw, const CommandsConfig& c);
};

}  // namespace dppo
