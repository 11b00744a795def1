// Transitions of one iteration, T steps x E envs, and what the update derives from them.
#pragma once

#include <torch/torch.h>

#include "dppo/nn/actor_critic.h"

namespace dppo {

struct Rollout {
  Rollout(int64_t steps, int64_t envs, const PolicyShape& shape);

  int64_t steps() const { return rewards.size(0); }
  int64_t envs() const { return rewards.size(1); }

  // Filled step by step while acting.
  torch::Tensor obs;          // [T, E, O] normalised observations
  torch::Tensor actions;      // [T, E, A]
  torch::Tensor log_probs;    // [T, E]
  torch::Tensor means;        // [T, E, A] action means (for the KL of the adaptive schedule)
  torch::Tensor beta;         // [T, E] risk parameter of each sample (raw)
  torch::Tensor rewards;      // [T, E]
  torch::Tensor terminated;   // [T, E] 1 = terminal state
  torch::Tensor timed_out;    // [T, E] 1 = episode cut by its time limit
  torch::Tensor values;       // [T, E, K] critic outputs at s_t
  torch::Tensor at_timeout;   // [T, E, K] critic outputs at the final observation, where timed out
  torch::Tensor last_values;  // [E, K] critic outputs at s_T
  torch::Tensor action_std;   // [A] action std while acting

  // Derived by Ppo::compute_targets.
  torch::Tensor advantages;     // [T, E]
  torch::Tensor value_targets;  // [T, E, M]: returns (M = 1) or SR(lambda) samples (M = N)
};

}  // namespace dppo
