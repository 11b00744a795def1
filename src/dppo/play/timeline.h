// A scripted timeline for `dppo record`: a TOML file of timed changes of the command and of beta.
//
//   duration = 8.0          # s of video
//   [[event]]
//   t = 0.0                 # s; every key below is optional and holds until changed
//   vx = 1.0                # m/s forward (vy: sideways, yaw_rate: rad/s)
//   beta = -1.5             # every robot, or a list with one beta per robot
//   [[event]]
//   t = 4.0
//   beta = 1.5
//   reset = true            # robots back to their start
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dppo/play/teleop.h"

namespace dppo {

struct TimelineEvent {
  double t = 0;
  std::optional<double> vx, vy, yaw_rate;
  std::vector<double> betas;  // empty: unchanged; one value: every robot
  bool reset = false;
};

struct Timeline {
  std::string source;  // file name, for messages
  double duration = 0;
  std::vector<TimelineEvent> events;  // sorted by t
};

// Throw dppo::ConfigError naming the file and the key (unknown key, wrong type, bad range).
Timeline parse_timeline(const std::string& text, const std::string& source);
Timeline load_timeline(const std::string& path);
// Checks the betas against the number of robots and the policy's range, the speeds against limits.
void check_timeline(const Timeline& timeline, int robots, const TeleopLimits& limits);

// The state after the events with from <= t < to.
TeleopState apply_events(const Timeline& timeline, double from, double to, TeleopState state);

}  // namespace dppo
