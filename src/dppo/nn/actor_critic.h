// The policy of a run: observation normaliser, Gaussian actor (sees beta) and critic (by default
// does not: the beta column is removed from its input). One module, saved and loaded as a whole.
#pragma once

#include <torch/torch.h>

#include "dppo/nn/networks.h"
#include "dppo/nn/policy_config.h"

namespace dppo {

struct PolicyShape {
  int64_t num_obs = 0;
  int64_t num_actions = 0;
  int64_t beta_column = -1;    // -1: the task has no beta
  int64_t critic_outputs = 1;  // 1 = expected value, N = quantiles
};

class ActorCriticImpl : public torch::nn::Module {
 public:
  ActorCriticImpl(const PolicyShape& shape, const PolicyConfig& config);

  const PolicyShape& shape() const { return shape_; }
  bool normalizes() const { return normalize_; }
  const torch::Tensor& critic_columns() const { return critic_columns_; }
  torch::Tensor normalize(const torch::Tensor& raw_obs);  // [B, num_obs]
  void update_normalizer(const torch::Tensor& raw_obs);   // no-op when normalisation is off
  torch::Tensor action_mean(const torch::Tensor& obs) { return actor->mean(obs); }
  torch::Tensor critic_values(const torch::Tensor& obs);  // [B, critic_outputs]

  GaussianActor actor{nullptr};
  torch::nn::Sequential critic{nullptr};
  EmpiricalNormalizer normalizer{nullptr};

 private:
  PolicyShape shape_;
  bool normalize_;
  torch::Tensor critic_columns_;  // observation columns the critic reads
};
TORCH_MODULE(ActorCritic);

}  // namespace dppo
