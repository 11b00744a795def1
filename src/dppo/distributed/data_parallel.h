// What data-parallel training adds to an algorithm: each rank learns from its own envs' samples
// and the ranks combine them so that N ranks x E envs behave as one run of N x E envs. Every
// function is the single-process computation when the collective is alone.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

#include "dppo/distributed/collective.h"
#include "dppo/nn/actor_critic.h"

namespace dppo {

// Averages the gradients of `parameters` over the ranks, and `scalars` with them, in one
// all-reduce; after it every rank holds the same gradients.
void average_gradients(Collective& collective, const std::vector<torch::Tensor>& parameters,
                       std::vector<double>& scalars);
inline void average_gradients(Collective& collective,
                              const std::vector<torch::Tensor>& parameters) {
  std::vector<double> none;
  average_gradients(collective, parameters, none);
}

// (x - mean) / (std + 1e-8), with the mean and unbiased std of every rank's x together.
torch::Tensor normalize_over_ranks(Collective& collective, const torch::Tensor& x);

// The policy's observation normaliser updated with the observations [B, O] of every rank.
void update_normalizer(Collective& collective, ActorCritic& policy, const torch::Tensor& raw_obs);

// A 64-bit hash of a module's parameters and buffers: equal on two ranks iff (up to collisions)
// they hold bit-identical values.
uint64_t fingerprint(const torch::nn::Module& module);

// Throws RankLost naming `what` unless every rank's `value` equals rank 0's.
void require_identical(Collective& collective, uint64_t value, const std::string& what);

}  // namespace dppo
