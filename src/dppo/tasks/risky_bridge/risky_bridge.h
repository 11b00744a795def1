// risky_bridge: a point mass walks from the origin to a goal line x = goal_x. A pit lies in
// between; a narrow bridge crosses it straight ahead, where random gusts sometimes push the walker
// into the pit (episode over, goal reward lost); beside the pit, safe but slow (muddy) lanes let it
// pass at the cost of a sideways detour and time. The bridge has the higher mean return and the
// worse low tail, so risk-averse and risk-seeking policies must take different routes.
//
// Observation [x, y, beta]; action [dx, dy] in units of max_step (norm clipped to 1).
// Episode metrics: took_bridge, fell, reached_goal (0 or 1 each).
#pragma once

#include <memory>

#include "dppo/config/train_config.h"
#include "dppo/env/vec_env.h"
#include "dppo/tasks/registry.h"

namespace dppo {

class RiskyBridgeEnv final : public Env {
 public:
  static EnvSpec spec();
  RiskyBridgeEnv(const RiskyBridgeConfig& config, BetaRange beta_range,
                 std::optional<double> fixed_beta);

  void reset(Rng& rng) override;
  StepResult step(const float* action, Rng& rng) override;
  void observe(float* obs) const override;
  void episode_metrics(double* out) const override;

  bool on_bridge() const;
  bool in_pit() const;
  bool in_lane() const;  // beside the pit, where walking is slower

 private:
  double distance_to_goal() const;

  RiskyBridgeConfig config_;
  BetaRange beta_range_;
  std::optional<double> fixed_beta_;
  double x_ = 0, y_ = 0, beta_ = 0;
  int steps_ = 0;
  bool took_bridge_ = false, fell_ = false, reached_ = false;
};

std::unique_ptr<VecEnv> make_risky_bridge(const TrainConfig& config, const TaskOptions& options,
                                          int num_envs);

}  // namespace dppo
