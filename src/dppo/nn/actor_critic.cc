#include "dppo/nn/actor_critic.h"

namespace dppo {

ActorCriticImpl::ActorCriticImpl(const PolicyShape& shape, const PolicyConfig& config)
    : shape_(shape), normalize_(config.normalize_observations) {
  std::vector<int64_t> columns;
  for (int64_t c = 0; c < shape.num_obs; ++c) {
    if (c != shape.beta_column || config.critic_sees_beta) columns.push_back(c);
  }
  critic_columns_ = torch::tensor(columns, torch::kLong);
  actor = register_module(
      "actor", GaussianActor(shape.num_obs, shape.num_actions, config.actor_hidden,
                             config.activation, config.init_noise_std, config.min_noise_std));
  critic =
      register_module("critic", make_mlp(static_cast<int64_t>(columns.size()), config.critic_hidden,
                                         shape.critic_outputs, config.activation));
  normalizer = register_module("normalizer", EmpiricalNormalizer(shape.num_obs));
}

torch::Tensor ActorCriticImpl::normalize(const torch::Tensor& raw_obs) {
  return normalize_ ? normalizer->forward(raw_obs) : raw_obs;
}

void ActorCriticImpl::update_normalizer(const torch::Tensor& raw_obs) {
  if (normalize_) normalizer->update(raw_obs);
}

torch::Tensor ActorCriticImpl::critic_values(const torch::Tensor& obs) {
  return critic->forward(obs.index_select(1, critic_columns_));
}

}  // namespace dppo
