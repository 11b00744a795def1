#include "dppo/nn/actor_critic.h"

#include <stdexcept>

namespace dppo {

ActorCriticImpl::ActorCriticImpl(const PolicyShape& shape, const PolicyConfig& config)
    : shape_(shape), normalize_(config.normalize_observations) {
  std::vector<int64_t> columns;
  for (int64_t c = 0; c < shape.num_obs; ++c) {
    // a Q critic always reads beta: its future actions are those of the beta-conditioned actor
    if (c != shape.beta_column || config.critic_sees_beta || shape.squashed()) columns.push_back(c);
  }
  critic_columns_ = torch::tensor(columns, torch::kLong);
  actor =
      register_module("actor", GaussianActor(shape.num_obs, shape.num_actions, config.actor_hidden,
                                             config.activation, config.init_noise_std,
                                             config.min_noise_std, shape.squashed()));
  const int64_t critic_inputs =
      static_cast<int64_t>(columns.size()) + (shape.squashed() ? shape.num_actions : 0);
  critic = register_module("critic", make_mlp(critic_inputs, config.critic_hidden,
                                              shape.critic_outputs, config.activation));
  normalizer = register_module("normalizer", EmpiricalNormalizer(shape.num_obs));
}

torch::Tensor ActorCriticImpl::normalize(const torch::Tensor& raw_obs) {
  return normalize_ ? normalizer->forward(raw_obs) : raw_obs;
}

void ActorCriticImpl::update_normalizer(const torch::Tensor& raw_obs) {
  if (normalize_) normalizer->update(raw_obs);
}

torch::Tensor ActorCriticImpl::deterministic_action(const torch::Tensor& obs) {
  const auto mean = actor->mean(obs);
  return shape_.squashed() ? shape_.action_limit * torch::tanh(mean) : mean;
}

torch::Tensor ActorCriticImpl::sampled_action(const torch::Tensor& obs,
                                              torch::Generator& generator) {
  if (!shape_.squashed()) {
    const auto mean = actor->mean(obs);
    return mean + actor->std() * torch::randn(mean.sizes(), generator, mean.options());
  }
  const auto [mean, log_std] = actor->mean_and_log_std(obs);
  const auto noise = torch::randn(mean.sizes(), generator, mean.options());
  return shape_.action_limit * torch::tanh(mean + log_std.exp() * noise);
}

torch::Tensor ActorCriticImpl::critic_values(const torch::Tensor& obs) {
  if (shape_.squashed()) return q_values(obs, torch::tanh(actor->mean(obs)));
  return critic->forward(obs.index_select(1, critic_columns_));
}

torch::Tensor ActorCriticImpl::q_input(const torch::Tensor& obs,
                                       const torch::Tensor& squashed_actions) const {
  return torch::cat({obs.index_select(1, critic_columns_), squashed_actions}, 1);
}

namespace {

// `source`'s first critic weight [H, C] with a zero column where `target`'s critic reads beta,
// or undefined when the two critics read the same columns
torch::Tensor widened_for_beta(const ActorCriticImpl& source, const ActorCriticImpl& target,
                               const torch::Tensor& weight) {
  const int64_t beta = target.shape().beta_column;
  const auto reads = [beta](const ActorCriticImpl& p) {
    return beta >= 0 && (p.critic_columns() == beta).any().item<bool>();
  };
  if (!reads(target) || reads(source)) return {};
  const int64_t at = (target.critic_columns() < beta).sum().item<int64_t>();
  const auto zero = torch::zeros({weight.size(0), 1}, weight.options());
  return torch::cat({weight.narrow(1, 0, at), zero, weight.narrow(1, at, weight.size(1) - at)}, 1);
}

}  // namespace

void copy_policy_weights(const ActorCriticImpl& source, ActorCriticImpl& target) {
  torch::NoGradGuard no_grad;
  const std::string first_critic_weight = "critic." + target.critic->named_parameters().keys()[0];
  auto from = source.named_parameters();
  for (const auto& item : source.named_buffers()) from.insert(item.key(), item.value());
  auto to = target.named_parameters();
  for (const auto& item : target.named_buffers()) to.insert(item.key(), item.value());
  for (auto& item : to) {
    const torch::Tensor* found = from.find(item.key());
    if (found == nullptr) throw std::runtime_error("the start policy has no " + item.key());
    torch::Tensor value = *found;
    if (item.key() == first_critic_weight) {
      const auto widened = widened_for_beta(source, target, value);
      if (widened.defined()) value = widened;
    }
    if (!value.sizes().equals(item.value().sizes())) {
      throw std::runtime_error(c10::str("the start policy's ", item.key(), " is ", found->sizes(),
                                        ", the config makes it ", item.value().sizes()));
    }
    item.value().copy_(value);
  }
}

}  // namespace dppo
