// Configuration of the risky_bridge testbed ("risky_bridge.*"), its keys and their checks.
#pragma once

#include <vector>

#include "dppo/util/field.h"

namespace dppo {

struct RiskyBridgeConfig {
  double goal_x = 6.0;         // m, the goal line x = goal_x; start at x = 0
  double pit_x_min = 2.0;      // m, the pit lies beside the walkway (y < 0) for x in
  double pit_x_max = 4.0;      // m   [pit_x_min, pit_x_max]; elsewhere y = 0 is a wall
  double walkway_width = 2.0;  // m, walkable y in [0, walkway_width]
  double bridge_width = 0.5;   // m, the fast strip along the pit edge: "taking the bridge"
  double max_step = 0.25;      // m per step at full speed (action clipped to [-1, 1]^2, norm 1)
  double slow_speed = 0.5;     // speed factor at gust_push or more from the edge
  // closer, the speed factor is slow + (1 - slow) (1 - (y / gust_push)^speed_exponent): at 2 the
  // speed stops rising near the edge, so each risk level has its own distance from it (at 1, the
  // earlier profile, every seeking beta walks on the edge itself and their fall rates tie)
  double speed_exponent = 2.0;
  double gust_probability = 0.04;       // per step beside the pit
  double gust_push = 1.0;               // m, a gust pushes toward the pit by U(0, gust_push)
  double start_y = 1.0;                 // m
  double start_noise = 0.1;             // m, uniform start offset in y (evaluation)
  double train_spawn_half_width = 0.8;  // m, uniform start offset in y while training
  double progress_reward = 4.0;         // per m of x gained
  double step_cost = 0.5;               // per step
  double goal_reward = 4.0;
  double fall_penalty = 3.0;
  int max_steps = 60;  // timeout
};

std::vector<Field> risky_bridge_fields(RiskyBridgeConfig& c);
void validate_risky_bridge(const RiskyBridgeConfig& c);  // throws ConfigError

}  // namespace dppo
