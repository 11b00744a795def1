#include "dppo/algo/ppo.h"

#include "dppo/algo/returns.h"
#include "dppo/algo/sr_lambda.h"
#include "dppo/algo/value_losses.h"
#include "dppo/risk/distortion_tensor.h"

namespace dppo {

namespace {
torch::Tensor flat(const torch::Tensor& t) {
  return t.dim() == 2 ? t.reshape({-1}) : t.reshape({-1, t.size(-1)});
}
}  // namespace

Ppo::Ppo(ActorCritic policy, const TrainConfig& config)
    : policy_(std::move(policy)),
      ppo_(config.ppo),
      critic_(config.critic),
      metric_(risk_metric(config)),
      distributional_(is_distributional(config)),
      optimizer_(policy_->parameters(), torch::optim::AdamOptions(config.ppo.learning_rate)),
      learning_rate_(config.ppo.learning_rate) {}

void Ppo::set_learning_rate(double lr) {
  learning_rate_ = lr;
  for (auto& group : optimizer_.param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  }
}

torch::Tensor Ppo::risk_values(const torch::Tensor& critic_outputs,
                               const torch::Tensor& beta) const {
  if (!distributional_) return critic_outputs.select(-1, 0);
  const auto rows = critic_outputs.reshape({-1, critic_outputs.size(-1)});
  return distorted_value(metric_, rows, beta.reshape({-1})).reshape(beta.sizes());
}

void Ppo::compute_targets(Rollout& r, torch::Generator& generator) const {
  torch::NoGradGuard no_grad;
  const auto next = successor(r.values, r.last_values, r.at_timeout, r.timed_out);
  const auto done = torch::clamp_max(r.terminated + r.timed_out, 1.0);
  const auto values = risk_values(r.values, r.beta);
  const auto next_values = risk_values(next, r.beta);
  auto advantages = generalized_advantages(r.rewards, values, next_values, r.terminated, done,
                                           ppo_.gamma, ppo_.lambda);
  if (distributional_) {
    r.value_targets = sr_lambda_targets(r.rewards, r.values, next, r.terminated, done, ppo_.gamma,
                                        critic_.sr_lambda, generator);
  } else {
    r.value_targets = (advantages + values).unsqueeze(-1);
  }
  if (ppo_.normalize_advantages) {
    advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8);
  }
  r.advantages = advantages;
}

torch::Tensor Ppo::value_loss(const torch::Tensor& pred, const torch::Tensor& old_values,
                              const torch::Tensor& targets, torch::Generator& generator) const {
  if (!distributional_) {
    const auto returns = targets.select(-1, 0);
    const auto v = pred.select(-1, 0);
    const auto error = (v - returns).pow(2);
    if (!ppo_.clip_value_loss) return error.mean();
    const auto old = old_values.select(-1, 0);
    const auto clipped = old + (v - old).clamp(-ppo_.clip, ppo_.clip);
    return torch::max(error, (clipped - returns).pow(2)).mean();
  }
  if (critic_.loss == "quantile_huber")
    return quantile_huber_loss(pred, targets, critic_.huber_kappa);
  if (critic_.loss == "quantile_l1") return quantile_l1_loss(pred, targets);
  if (critic_.energy_samples > 0) {
    return energy_distance(resample(pred, critic_.energy_samples, generator),
                           resample(targets, critic_.energy_samples, generator));
  }
  return energy_distance(pred, targets);
}

void Ppo::adapt_learning_rate(const torch::Tensor& old_means, const torch::Tensor& old_std,
                              const torch::Tensor& means, double& kl_out) {
  torch::NoGradGuard no_grad;
  const auto std = policy_->actor->std();
  const auto kl = (torch::log(std / old_std) +
                   (old_std.pow(2) + (old_means - means).pow(2)) / (2 * std.pow(2)) - 0.5)
                      .sum(-1)
                      .mean()
                      .item<double>();
  kl_out = kl;
  if (ppo_.schedule != "adaptive") return;
  if (kl > 2 * ppo_.desired_kl) {
    set_learning_rate(std::max(1e-5, learning_rate_ / 1.5));
  } else if (kl < ppo_.desired_kl / 2 && kl > 0) {
    set_learning_rate(std::min(1e-2, learning_rate_ * 1.5));
  }
}

UpdateStats Ppo::update(const Rollout& r, torch::Generator& generator) {
  const auto obs = flat(r.obs), actions = flat(r.actions), old_log_probs = flat(r.log_probs);
  const auto old_means = flat(r.means), advantages = flat(r.advantages);
  const auto old_values = flat(r.values), targets = flat(r.value_targets);
  const int64_t total = obs.size(0);
  const int64_t batch = total / ppo_.minibatches;
  UpdateStats stats;
  int updates = 0;
  for (int epoch = 0; epoch < ppo_.epochs; ++epoch) {
    const auto order = torch::randperm(total, generator, torch::kLong);
    for (int m = 0; m < ppo_.minibatches; ++m) {
      const auto index = order.slice(0, m * batch, (m + 1) * batch);
      const auto obs_b = obs.index_select(0, index);
      const auto adv_b = advantages.index_select(0, index);

      // policy: clipped surrogate on the probability ratio
      const auto means = policy_->action_mean(obs_b);
      double kl = 0;
      adapt_learning_rate(old_means.index_select(0, index), r.action_std, means, kl);
      const auto log_probs = policy_->actor->log_prob(means, actions.index_select(0, index));
      const auto ratio = torch::exp(log_probs - old_log_probs.index_select(0, index));
      const auto surrogate =
          -torch::min(ratio * adv_b, ratio.clamp(1 - ppo_.clip, 1 + ppo_.clip) * adv_b).mean();
      const auto entropy = policy_->actor->entropy();

      // critic
      const auto pred = policy_->critic_values(obs_b);
      const auto v_loss = value_loss(pred, old_values.index_select(0, index),
                                     targets.index_select(0, index), generator);

      const auto loss = surrogate + ppo_.value_coef * v_loss - ppo_.entropy_coef * entropy;
      optimizer_.zero_grad();
      loss.backward();
      torch::nn::utils::clip_grad_norm_(policy_->parameters(), ppo_.max_grad_norm);
      optimizer_.step();

      stats.surrogate_loss += surrogate.item<double>();
      stats.value_loss += v_loss.item<double>();
      stats.entropy += entropy.item<double>();
      stats.kl += kl;
      stats.clip_fraction +=
          ((ratio - 1).abs() > ppo_.clip).to(torch::kFloat).mean().item<double>();
      ++updates;
    }
  }
  for (double* s : {&stats.surrogate_loss, &stats.value_loss, &stats.entropy, &stats.kl,
                    &stats.clip_fraction}) {
    *s /= std::max(updates, 1);
  }
  stats.learning_rate = learning_rate_;
  return stats;
}

}  // namespace dppo
