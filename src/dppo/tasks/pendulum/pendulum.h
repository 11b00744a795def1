// pendulum: Gym's Pendulum-v1 swing-up, a classic continuous-control benchmark to check the
// algorithms on in seconds (no risk in it: the task has no beta). A pole of mass m and length l
// hangs from a motor; theta = 0 is upright.
//   theta_dot += (3 g / (2 l) sin(theta) + 3 / (m l^2) u) dt, clipped to +-max_speed
//   theta     += theta_dot dt
//   reward = -(wrap(theta)^2 + 0.1 theta_dot^2 + 0.001 u^2)
// Observation [cos theta, sin theta, theta_dot]; action [u / max_torque] clipped to [-1, 1].
// Episodes start at theta ~ U(-pi, pi), theta_dot ~ U(-1, 1) and time out after max_steps.
// Episode metric: upright_share, the share of steps within 0.5 rad of upright.
#pragma once

#include <memory>

#include "dppo/env/vec_env.h"
#include "dppo/tasks/pendulum/pendulum_config.h"
#include "dppo/tasks/task_interface.h"

namespace dppo {

class PendulumEnv final : public Env {
 public:
  static EnvSpec spec(const PendulumConfig& config);
  explicit PendulumEnv(const PendulumConfig& config) : config_(config) {}

  void reset(Rng& rng) override;
  StepResult step(const float* action, Rng& rng) override;
  void observe(float* obs) const override;
  void episode_metrics(double* out) const override;

  void set_state(double theta, double theta_dot) { theta_ = theta, theta_dot_ = theta_dot; }
  double theta() const { return theta_; }
  double theta_dot() const { return theta_dot_; }

 private:
  PendulumConfig config_;
  double theta_ = 0, theta_dot_ = 0;
  int steps_ = 0, upright_steps_ = 0;
};

std::unique_ptr<VecEnv> make_pendulum(const PendulumConfig& config, const TaskContext& context,
                                      const TaskOptions& options, int num_envs);

}  // namespace dppo
