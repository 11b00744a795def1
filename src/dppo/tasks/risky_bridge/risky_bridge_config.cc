#include "dppo/tasks/risky_bridge/risky_bridge_config.h"

namespace dppo {

std::vector<Field> risky_bridge_fields(RiskyBridgeConfig& rb) {
  return {
      {"risky_bridge.goal_x", &rb.goal_x, "m, the goal line x = goal_x", 0.1, 1000},
      {"risky_bridge.pit_x_min", &rb.pit_x_min, "m, start of the pit beside the walkway", 0, 1000},
      {"risky_bridge.pit_x_max", &rb.pit_x_max, "m, end of the pit", 0, 1000},
      {"risky_bridge.walkway_width", &rb.walkway_width, "m, walkable y in [0, width]", 0.1, 1000},
      {"risky_bridge.bridge_width", &rb.bridge_width, "m, the fast strip along the edge", 0, 1000},
      {"risky_bridge.max_step", &rb.max_step, "m, largest move per step", 1e-3, 100},
      {"risky_bridge.slow_speed", &rb.slow_speed, "speed factor far from the edge", 0.01, 1},
      {"risky_bridge.speed_exponent", &rb.speed_exponent,
       "shape of the speed rise toward the edge (1 = linear)", 1, 100},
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
}

void validate_risky_bridge(const RiskyBridgeConfig& c) {
  if (c.pit_x_max <= c.pit_x_min) {
    throw ConfigError("config: key 'risky_bridge.pit_x_max': must exceed risky_bridge.pit_x_min");
  }
}

}  // namespace dppo
