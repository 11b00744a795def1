#include "dppo/tasks/pendulum/pendulum_config.h"

namespace dppo {

std::vector<Field> pendulum_fields(PendulumConfig& c) {
  return {
      {"pendulum.max_torque", &c.max_torque, "N m, torque at action +-1", 1e-3, 1e3},
      {"pendulum.max_speed", &c.max_speed, "rad/s, angular velocity clip", 1e-3, 1e3},
      {"pendulum.dt", &c.dt, "s per step", 1e-4, 1},
      {"pendulum.gravity", &c.gravity, "m/s^2", 0, 100},
      {"pendulum.mass", &c.mass, "kg", 1e-3, 1e3},
      {"pendulum.length", &c.length, "m", 1e-3, 1e3},
      {"pendulum.max_steps", &c.max_steps, "steps before timeout", 1, 1e6},
  };
}

void validate_pendulum(const PendulumConfig& c) {
  if (c.max_speed * c.dt > 3.14159265358979) {
    throw ConfigError(
        "config: key 'pendulum.dt': max_speed x dt exceeds pi rad per step (the angle would "
        "alias)");
  }
}

}  // namespace dppo
