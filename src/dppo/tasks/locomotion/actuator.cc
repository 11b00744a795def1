#include "dppo/tasks/locomotion/actuator.h"

#include <torch/script.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include "dppo/tasks/locomotion/lstm_actuator.h"
#include "dppo/util/files.h"

namespace dppo {

void PdActuator::torques(const double* position_error, const double* velocity, double* out) {
  for (int j = 0; j < kNumJoints; ++j) out[j] = kp_ * position_error[j] - kd_ * velocity[j];
}

double motor_torque(double torque, double velocity, const ControlConfig& control) {
  double limit = control.torque_limit;
  if (control.velocity_limit > 0 && torque * velocity > 0) {
    limit *= std::max(0.0, 1.0 - std::abs(velocity) / control.velocity_limit);
  }
  return std::clamp(torque, -limit, limit);
}

namespace {

// A TorchScript module mapping [12, 2 * kActuatorHistory] to 12 torques.
class NetworkActuator final : public Actuator {
 public:
  explicit NetworkActuator(const std::string& path) : module_(load(path)) {
    // a network of the wrong shape fails here, at load, not in the middle of a run
    reset();
    double e[kNumJoints] = {}, v[kNumJoints] = {}, out[kNumJoints];
    try {
      torques(e, v, out);
    } catch (const c10::Error& error) {
      throw std::runtime_error(
          "control.actuator_network: '" + path +
          "' does not map [12, 6] to 12 torques: " + error.what_without_backtrace());
    }
    reset();
  }

  void reset() override { history_ = torch::zeros({kNumJoints, 2 * kActuatorHistory}); }

  void torques(const double* position_error, const double* velocity, double* out) override {
    auto h = history_.accessor<float, 2>();
    for (int j = 0; j < kNumJoints; ++j) {
      for (int k = kActuatorHistory - 1; k > 0; --k) {
        h[j][k] = h[j][k - 1];
        h[j][kActuatorHistory + k] = h[j][kActuatorHistory + k - 1];
      }
      h[j][0] = static_cast<float>(position_error[j]);
      h[j][kActuatorHistory] = static_cast<float>(velocity[j]);
    }
    torch::NoGradGuard no_grad;
    const at::Tensor tau = module_.forward({history_}).toTensor().reshape({-1}).to(torch::kFloat);
    if (tau.numel() != kNumJoints) {
      throw std::runtime_error("control.actuator_network: the network must return 12 torques");
    }
    const float* t = tau.data_ptr<float>();
    for (int j = 0; j < kNumJoints; ++j) out[j] = t[j];
  }

 private:
  static torch::jit::Module load(const std::string& path) {
    try {
      torch::jit::Module module = torch::jit::load(path);
      module.eval();
      return module;
    } catch (const std::exception& e) {
      throw std::runtime_error("control.actuator_network: cannot load '" + path +
                               "' as TorchScript: " + e.what());
    }
  }

  torch::jit::Module module_;
  at::Tensor history_;
};

// An LSTM actuator file's weights, read once per process and path (every env of a batch has its
// own actuator state, all share the weights).
std::shared_ptr<const LstmActuatorWeights> lstm_weights(const std::string& path) {
  if (path.empty()) return anydrive_v3_weights();
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const LstmActuatorWeights>> read;
  std::lock_guard<std::mutex> lock(mutex);
  auto& weights = read[path];
  if (!weights) {
    const std::string source = "control.actuator_network '" + path + "'";
    weights = read_lstm_actuator(read_regular_file(path, 64 << 20), source);
  }
  return weights;
}

}  // namespace

std::unique_ptr<Actuator> make_actuator(const ControlConfig& control) {
  if (control.actuator == "lstm") {
    return std::make_unique<LstmActuator>(lstm_weights(control.actuator_network));
  }
  if (control.actuator == "pd") return std::make_unique<PdActuator>(control.kp, control.kd);
  if (control.actuator == "network") {
    if (control.actuator_network.empty()) {
      throw std::runtime_error(
          "control.actuator_network: required when control.actuator = network");
    }
    return std::make_unique<NetworkActuator>(control.actuator_network);
  }
  throw std::runtime_error("control.actuator: expected lstm, pd or network, got '" +
                           control.actuator + "'");
}

}  // namespace dppo
