// Actuator models: joint torques from the position error and velocity, evaluated at every sim
// step: legged_gym's LSTM actuator network (the default, lstm_actuator.h), PD, or an MLP actuator
// network over a history (TorchScript).
#pragma once

#include <memory>

#include "dppo/tasks/locomotion/locomotion_config.h"
#include "dppo/tasks/locomotion/robot.h"

namespace dppo {

class Actuator {
 public:
  virtual ~Actuator() = default;
  virtual void reset() {}
  // position_error = target - q and velocity = dq, per joint; torques before the torque limit
  virtual void torques(const double* position_error, const double* velocity, double* out) = 0;
};

class PdActuator final : public Actuator {
 public:
  PdActuator(double kp, double kd) : kp_(kp), kd_(kd) {}
  void torques(const double* position_error, const double* velocity, double* out) override;

 private:
  double kp_, kd_;
};

// The torque a joint's motor gives for the actuator's `torque` at joint `velocity`: clipped to
// control.torque_limit, and when driving (torque along the velocity) to the torque-speed line
// torque_limit * (1 - |velocity| / velocity_limit) if control.velocity_limit > 0. Braking is
// not limited below torque_limit.
double motor_torque(double torque, double velocity, const ControlConfig& control);

// The actuator of a config (control.actuator lstm | pd | network); throws std::runtime_error
// naming control.actuator_network when the network cannot be loaded or has the wrong shape.
std::unique_ptr<Actuator> make_actuator(const ControlConfig& control);

// Rows of the network actuator's input: for each joint, [error_t, error_t-1, error_t-2,
// velocity_t, velocity_t-1, velocity_t-2] (sim steps; Hwangbo et al. 2019), output one torque.
constexpr int kActuatorHistory = 3;

}  // namespace dppo
