// legged_gym's learned actuator model: a 2-layer LSTM (hidden 8) per joint mapping the joint's
// (position error, velocity) at every physics step to its torque (Hwangbo et al. 2019's ANYdrive
// network, as legged_gym ships it in anydrive_v3_lstm.pt). The weights are read once from the
// TorchScript file through LibTorch; the network then runs natively in double, the 12 joints of a
// robot side by side (the loops over joints are what the compiler vectorises), with its (h, c)
// state per joint zeroed at the robot's reset, as legged_gym does. In double it is the network's
// exact value: LibTorch's own float run of the file is 1.4e-5 N m off it over 1000 random steps
// (tests/robot_model_test.cc), the float rounding of legged_gym's GPU run.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "dppo/tasks/locomotion/actuator.h"

namespace dppo {

struct LstmActuatorWeights {
  static constexpr int kHidden = 8, kGates = 4 * kHidden;   // PyTorch's gate order i, f, g, o
  double ih0[kGates][2], hh0[kGates][kHidden], b0[kGates];  // b = bias_ih + bias_hh
  double ih1[kGates][kHidden], hh1[kGates][kHidden], b1[kGates];
  double out[kHidden], out_bias;
  double in_scale[2], out_scale;  // input x in_scale, torque = out_scale x linear(h)
};

// The weights of a TorchScript LSTM actuator module (lstm.* of an nn.LSTM(2, 8, 2,
// batch_first), linear.* of an nn.Linear(8, 1), buffers in_scale [2] and out_scale [1]) from
// the file's bytes; throws std::runtime_error naming `source` and the missing or misshapen part.
std::shared_ptr<const LstmActuatorWeights> read_lstm_actuator(const std::string& bytes,
                                                              const std::string& source);
// legged_gym's ANYdrive v3 network (assets/robots/anymal_c/anydrive_v3_lstm.pt, compiled into
// the library, its sha256 checked when CMake reads it), read once per process.
std::shared_ptr<const LstmActuatorWeights> anydrive_v3_weights();
const char* anydrive_v3_sha256();

class LstmActuator final : public Actuator {
 public:
  explicit LstmActuator(std::shared_ptr<const LstmActuatorWeights> weights);
  void reset() override;
  void torques(const double* position_error, const double* velocity, double* out) override;

 private:
  using Layer = std::array<std::array<double, kNumJoints>, LstmActuatorWeights::kHidden>;
  std::shared_ptr<const LstmActuatorWeights> w_;
  Layer h0_{}, c0_{}, h1_{}, c1_{};  // [hidden][joint]
};

}  // namespace dppo
