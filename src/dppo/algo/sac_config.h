// The section of the off-policy algorithms ([sac]): SAC (Haarnoja et al. 2018, with
// automatic temperature) and DSAC (Ma et al. 2020: SAC with twin quantile critics whose actor
// maximises the risk-distorted value, the paper's off-policy baseline). Defaults follow the
// authors' rsl_rl (algorithms/sac.py) except where docs/variants.md ("SAC and DSAC") says why.
#pragma once

namespace dppo {

struct SacConfig {
  double actor_learning_rate = 1e-4;
  double critic_learning_rate = 1e-3;
  double initial_alpha = 0.2;  // entropy temperature
  double alpha_learning_rate = 1e-3;
  double target_entropy_per_action = -1;  // target entropy = this * actions (Haarnoja: -|A|)
  double polyak = 0.995;                  // target <- polyak target + (1 - polyak) online
  double max_grad_norm = 1.0;
  double gamma = 0.99;
  double action_limit = 1.0;  // actions are limit * tanh(u); the authors use 100 (docs/variants.md)
  int replay_size = 1000000;  // transitions kept (ring)
  int batch_size = 256;       // transitions per gradient step
  int gradient_steps = 32;    // gradient steps per iteration (update-to-data ratio)
  int learning_starts = 10000;  // transitions of uniform random actions before the first update
};

}  // namespace dppo
