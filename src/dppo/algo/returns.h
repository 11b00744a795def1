// Advantage and value-target computation over a rollout of T steps x E envs.
//
// Conventions shared by both functions (all tensors [T, E, ...], float):
//   terminated[t]  1 where the episode ended in a terminal state at step t (nothing to bootstrap),
//   done[t]        1 where it ended at all (terminated or timed out): the next row is a new
//   episode, next_*[t]      the critic's estimate at the successor of step t: s_{t+1} inside an
//   episode, the
//                  true final observation at a timeout, s_T after the last step (see successor()).
#pragma once

#include <torch/types.h>

namespace dppo {

// The critic output at each step's successor: rows of `values` shifted by one, `last` after the
// final step, and `at_timeout` where an episode timed out. values, at_timeout [T, E, K]; last [E,
// K].
torch::Tensor successor(const torch::Tensor& values, const torch::Tensor& last,
                        const torch::Tensor& at_timeout, const torch::Tensor& timed_out);

// Truncated GAE (Schulman et al.) on scalar (possibly risk-distorted) values [T, E]:
//   delta_t = r_t + gamma (1 - terminated_t) next_value_t - value_t,
//   A_t = delta_t + gamma lambda (1 - done_t) A_{t+1}, and A = 0 past the rollout.
torch::Tensor generalized_advantages(const torch::Tensor& rewards, const torch::Tensor& values,
                                     const torch::Tensor& next_values,
                                     const torch::Tensor& terminated, const torch::Tensor& done,
                                     double gamma, double lambda);

}  // namespace dppo
