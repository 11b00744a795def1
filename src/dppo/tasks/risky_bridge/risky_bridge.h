// risky_bridge: a point mass walks along a walkway (y in [0, walkway_width]) from x = 0 to the goal
// line x = goal_x. Beside the middle section the walkway borders a pit (y < 0), and the walkway is
// fast along the edge (the "bridge", y < bridge_width) and slow far from it. There, gusts push the
// walker toward the pit by a random distance: walking the edge is quicker (higher mean return) but
// sometimes ends in the pit (episode over, goal reward lost), staying away from it is slow and
// safe. The trade-off is continuous in y, so a policy can find it by local improvement, and
// risk-averse and risk-seeking policies must walk differently.
//
// Observation [x, y, beta]; action [dx, dy] in units of max_step (clipped to the unit disc).
// Episode metrics: took_bridge (the route: on the edge strip beside the pit before any gust
// pushed the walker), touched_edge (on the strip at any step beside the pit, also when a gust put
// it there), fell, reached_goal.
#pragma once

#include <memory>

#include "dppo/env/vec_env.h"
#include "dppo/tasks/risky_bridge/risky_bridge_config.h"
#include "dppo/tasks/task_interface.h"

namespace dppo {

class RiskyBridgeEnv final : public Env {
 public:
  static EnvSpec spec(const RiskyBridgeConfig& config);
  RiskyBridgeEnv(const RiskyBridgeConfig& config, BetaRange beta_range, const TaskOptions& options);

  void reset(Rng& rng) override;
  StepResult step(const float* action, Rng& rng) override;
  void observe(float* obs) const override;
  void episode_metrics(double* out) const override;
  bool fix_beta(std::optional<double> beta) override;

  bool beside_pit() const;
  bool on_bridge() const;

 private:
  double speed_factor() const;

  RiskyBridgeConfig config_;
  BetaRange beta_range_;
  std::optional<double> options_beta_, fixed_beta_;  // the task's, fix_beta's or the task's
  bool evaluation_;
  double x_ = 0, y_ = 0, beta_ = 0;
  int steps_ = 0;
  bool took_bridge_ = false, touched_edge_ = false, pushed_ = false, fell_ = false,
       reached_ = false;
};

std::unique_ptr<VecEnv> make_risky_bridge(const RiskyBridgeConfig& config,
                                          const TaskContext& context, const TaskOptions& options,
                                          int num_envs);

}  // namespace dppo
