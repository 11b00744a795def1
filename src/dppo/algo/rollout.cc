#include "dppo/algo/rollout.h"

namespace dppo {

Rollout::Rollout(int64_t steps, int64_t envs, const PolicyShape& shape) {
  const int64_t k = shape.critic_outputs;
  obs = torch::zeros({steps, envs, shape.num_obs});
  actions = torch::zeros({steps, envs, shape.num_actions});
  log_probs = torch::zeros({steps, envs});
  means = torch::zeros({steps, envs, shape.num_actions});
  beta = torch::zeros({steps, envs});
  rewards = torch::zeros({steps, envs});
  terminated = torch::zeros({steps, envs});
  timed_out = torch::zeros({steps, envs});
  values = torch::zeros({steps, envs, k});
  at_timeout = torch::zeros({steps, envs, k});
  last_values = torch::zeros({envs, k});
  action_std = torch::ones({shape.num_actions});
}

}  // namespace dppo
