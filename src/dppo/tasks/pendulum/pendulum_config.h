// Configuration of the pendulum swing-up task ("pendulum.*"), its keys and their checks.
// Defaults are Gym's Pendulum-v1.
#pragma once

#include <vector>

#include "dppo/util/field.h"

namespace dppo {

struct PendulumConfig {
  double max_torque = 2.0;  // N m, at action +-1
  double max_speed = 8.0;   // rad/s, the angular velocity is clipped to it
  double dt = 0.05;         // s per step
  double gravity = 10.0;    // m/s^2
  double mass = 1.0;        // kg
  double length = 1.0;      // m
  int max_steps = 200;      // timeout
};

std::vector<Field> pendulum_fields(PendulumConfig& c);
void validate_pendulum(const PendulumConfig& c);  // throws ConfigError

}  // namespace dppo
