// The policy of a run: observation normaliser, Gaussian actor (sees beta) and critic (by default
// does not: the beta column is removed from its input). One module, saved and loaded as a whole.
// PPO's actor is a Gaussian with a state-independent std whose mean is the action; SAC's is a
// tanh-squashed Gaussian with a state-dependent std, its action limit * tanh(mean), and its critic
// is Q(s, a): it reads the squashed action a / limit in [-1, 1] after the observation columns.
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
  double action_limit = 0;     // 0 = Gaussian actor (PPO); > 0 = squashed to [-limit, limit] (SAC)
  bool squashed() const { return action_limit > 0; }  // and then the critic is Q(s, a)
};

class ActorCriticImpl : public torch::nn::Module {
 public:
  ActorCriticImpl(const PolicyShape& shape, const PolicyConfig& config);

  const PolicyShape& shape() const { return shape_; }
  bool normalizes() const { return normalize_; }
  const torch::Tensor& critic_columns() const { return critic_columns_; }
  torch::Tensor normalize(const torch::Tensor& raw_obs);  // [B, num_obs]
  void update_normalizer(const torch::Tensor& raw_obs);   // no-op when normalisation is off
  // the action the policy takes deterministically (eval, export, play): the mean, squashed by SAC
  torch::Tensor deterministic_action(const torch::Tensor& obs);
  // an action drawn as in training (the Gaussian around the mean; SAC's squashed after the draw)
  torch::Tensor sampled_action(const torch::Tensor& obs, torch::Generator& generator);
  // V(s) [B, critic_outputs]; a Q critic is evaluated at the deterministic action
  torch::Tensor critic_values(const torch::Tensor& obs);
  // Q(s, a) of a squashed policy for normalised obs and squashed actions in [-1, 1]
  torch::Tensor q_values(const torch::Tensor& obs, const torch::Tensor& squashed_actions) {
    return critic->forward(q_input(obs, squashed_actions));
  }
  // what a Q critic reads: its observation columns, then the squashed action
  torch::Tensor q_input(const torch::Tensor& obs, const torch::Tensor& squashed_actions) const;

  GaussianActor actor{nullptr};
  torch::nn::Sequential critic{nullptr};
  EmpiricalNormalizer normalizer{nullptr};

 private:
  PolicyShape shape_;
  bool normalize_;
  torch::Tensor critic_columns_;  // observation columns the critic reads
};
TORCH_MODULE(ActorCritic);

// Copies `source`'s weights (parameters and normaliser statistics) into `target`: another run's
// policy as the start of a new run. Every tensor must have the same name and shape in both, but
// one: a critic that reads beta where `source`'s did not (policy.critic_sees_beta turned on) gets
// a zero weight on that column, so that it starts as exactly `source`'s critic. Throws
// std::runtime_error naming the first tensor that does not fit.
void copy_policy_weights(const ActorCriticImpl& source, ActorCriticImpl& target);

}  // namespace dppo
