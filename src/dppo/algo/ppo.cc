#include "dppo/algo/ppo.h"

#include <ATen/CPUGeneratorImpl.h>

#include <cmath>
#include <string>

#include "dppo/algo/returns.h"
#include "dppo/algo/sr_lambda.h"
#include "dppo/algo/value_losses.h"
#include "dppo/distributed/data_parallel.h"
#include "dppo/risk/distortion_tensor.h"

namespace dppo {

namespace {
torch::Tensor flat(const torch::Tensor& t) {
  return t.dim() == 2 ? t.reshape({-1}) : t.reshape({-1, t.size(-1)});
}
}  // namespace

Ppo::Ppo(ActorCritic policy, const PpoConfig& ppo, const CriticConfig& critic, RiskMetric metric,
         int64_t num_envs, int64_t steps_per_env, uint64_t seed,
         std::shared_ptr<Collective> collective)
    : policy_(std::move(policy)),
      ppo_(ppo),
      critic_(critic),
      metric_(metric),
      optimizer_(policy_->parameters(), torch::optim::AdamOptions(ppo.learning_rate)),
      learning_rate_(ppo.learning_rate),
      generator_(at::make_generator<at::CPUGeneratorImpl>(seed)),
      rollout_(steps_per_env, num_envs, policy_->shape()),
      collective_(std::move(collective)),
      calibration_(
          num_envs, critic.outputs(), ppo.gamma,
          {critic.distributional() ? critic.calibration_every : 0, critic.calibration_window}) {}

torch::Tensor Ppo::act(const torch::Tensor& raw) {
  torch::NoGradGuard no_grad;
  Rollout& r = rollout_;
  const int64_t t = step_;
  if (t == 0) r.action_std = policy_->actor->std().detach().clone();
  update_normalizer(*collective_, policy_, raw);
  const auto obs = policy_->normalize(raw);
  const auto mean = policy_->actor->mean(obs);
  const auto actions = mean + r.action_std * torch::randn(mean.sizes(), generator_);
  r.obs[t] = obs;
  r.actions[t] = actions;
  r.means[t] = mean;
  r.log_probs[t] = policy_->actor->log_prob(mean, actions);
  r.values[t] = policy_->critic_values(obs);
  const int64_t beta_column = policy_->shape().beta_column;
  if (beta_column >= 0) r.beta[t] = raw.select(1, beta_column);
  return actions;
}

void Ppo::process_env_step(const EnvStep& step) {
  torch::NoGradGuard no_grad;
  Rollout& r = rollout_;
  const int64_t t = step_++;
  r.rewards[t] = step.rewards;
  r.terminated[t] = step.terminated;
  r.timed_out[t] = step.timed_out;
  // critic outputs at the true final observation of timed-out episodes, for bootstrapping
  const auto index = r.timed_out[t].nonzero().squeeze(1);
  if (index.numel() > 0) {
    const auto values =
        policy_->critic_values(policy_->normalize(step.final_obs.index_select(0, index)));
    r.at_timeout[t].index_copy_(0, index, values);
  }
  calibration_.observe_step(r.values[t], step.rewards, step.terminated, step.timed_out,
                            r.at_timeout[t]);
}

UpdateStats Ppo::update(const torch::Tensor& raw_obs) {
  if (step_ != rollout_.steps()) throw std::logic_error("Ppo::update before the rollout is full");
  {
    torch::NoGradGuard no_grad;
    rollout_.last_values = policy_->critic_values(policy_->normalize(raw_obs));
  }
  step_ = 0;
  compute_targets(rollout_, generator_);
  UpdateStats stats = optimize(rollout_, generator_);
  stats.emplace_back("action_std", policy_->actor->std().mean().item<double>());
  calibration_.end_iteration();
  for (auto& s : calibration_.stats()) stats.push_back(std::move(s));
  return stats;
}

void Ppo::save(torch::serialize::OutputArchive& archive) const {
  torch::serialize::OutputArchive policy_archive, optimizer_archive;
  policy_->save(policy_archive);
  optimizer_.save(optimizer_archive);
  archive.write("policy", policy_archive);
  archive.write("optimizer", optimizer_archive);
  archive.write("generator", generator_.get_state());
  archive.write("learning_rate", torch::tensor(learning_rate_, torch::kFloat64));
  calibration_.save(archive);
}

void Ppo::load(torch::serialize::InputArchive& archive) {
  load_module_checked(archive, "policy", *policy_);
  torch::serialize::InputArchive optimizer_archive;
  archive.read("optimizer", optimizer_archive);
  optimizer_.load(optimizer_archive);
  torch::Tensor generator_state, lr;
  archive.read("generator", generator_state);
  generator_.set_state(generator_state);
  archive.read("learning_rate", lr);
  set_learning_rate(lr.item<double>());
  calibration_.load(archive);
  step_ = 0;
}

void Ppo::set_learning_rate(double lr) {
  learning_rate_ = lr;
  for (auto& group : optimizer_.param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  }
}

torch::Tensor Ppo::risk_values(const torch::Tensor& critic_outputs,
                               const torch::Tensor& beta) const {
  if (!critic_.distributional()) return critic_outputs.select(-1, 0);
  const auto rows = critic_outputs.reshape({-1, critic_outputs.size(-1)});
  return distorted_value(metric_, rows, beta.reshape({-1})).reshape(beta.sizes());
}

void Ppo::compute_targets(Rollout& r, torch::Generator& generator) const {
  torch::NoGradGuard no_grad;
  const auto next = successor(r.values, r.last_values, r.at_timeout, r.timed_out);
  const auto done = torch::clamp_max(r.terminated + r.timed_out, 1.0);
  const auto values = risk_values(r.values, r.beta);
  const auto next_values = risk_values(next, r.beta);
  auto rewards = r.rewards;
  if (ppo_.terminal_premium && critic_.distributional()) {
    // the premium of a quantile critic: its distorted value minus its mean
    rewards = rewards + ppo_.gamma * r.terminated * (values - r.values.mean(-1));
  }
  auto advantages = generalized_advantages(rewards, values, next_values, r.terminated, done,
                                           ppo_.gamma, ppo_.lambda);
  if (critic_.distributional()) {
    // sorted once: every value loss is blind to the order of the targets, and the energy
    // distance then skips sorting them in each of the epochs
    r.value_targets = sorted_rows(sr_lambda_targets(r.rewards, r.values, next, r.terminated, done,
                                                    ppo_.gamma, critic_.sr_lambda, generator));
  } else {
    r.value_targets = (advantages + values).unsqueeze(-1);
  }
  if (ppo_.normalize_advantages) advantages = normalize_over_ranks(*collective_, advantages);
  r.advantages = advantages;
}

torch::Tensor Ppo::value_loss(const torch::Tensor& pred, const torch::Tensor& old_values,
                              const torch::Tensor& targets, torch::Generator& generator) const {
  if (!critic_.distributional()) {
    const auto returns = targets.select(-1, 0);
    const auto v = pred.select(-1, 0);
    const auto error = (v - returns).pow(2);
    if (!ppo_.clip_value_loss) return error.mean();
    const auto old = old_values.select(-1, 0);
    const auto clipped = old + (v - old).clamp(-ppo_.clip, ppo_.clip);
    return torch::max(error, (clipped - returns).pow(2)).mean();
  }
  if (critic_.loss == ValueLoss::kQuantileHuber) {
    return quantile_huber_loss(pred, targets, critic_.huber_kappa);
  }
  if (critic_.loss == ValueLoss::kQuantileL1) return quantile_l1_loss(pred, targets);
  if (critic_.energy_samples > 0) {
    return energy_distance(resample(pred, critic_.energy_samples, generator),
                           resample(targets, critic_.energy_samples, generator));
  }
  return energy_distance(pred, targets);
}

double Ppo::mean_kl(const torch::Tensor& old_means, const torch::Tensor& old_std,
                    const torch::Tensor& means) const {
  torch::NoGradGuard no_grad;
  const auto std = policy_->actor->std();
  return (torch::log(std / old_std) +
          (old_std.pow(2) + (old_means - means).pow(2)) / (2 * std.pow(2)) - 0.5)
      .sum(-1)
      .mean()
      .item<double>();
}

void Ppo::adapt_learning_rate(double kl) {
  if (ppo_.schedule != LearningRateSchedule::kAdaptive) return;
  if (kl > 2 * ppo_.desired_kl) {
    set_learning_rate(std::max(1e-5, learning_rate_ / 1.5));
  } else if (kl < ppo_.desired_kl / 2 && kl > 0) {
    set_learning_rate(std::min(1e-2, learning_rate_ * 1.5));
  }
}

namespace {

void require_finite(double value, const char* term, int epoch, int minibatch) {
  if (std::isfinite(value)) return;
  throw NumericalError(std::string(term) + " is not finite (" + std::to_string(value) + ", epoch " +
                       std::to_string(epoch + 1) + ", minibatch " + std::to_string(minibatch + 1) +
                       "); the step was not applied");
}

}  // namespace

UpdateStats Ppo::optimize(const Rollout& r, torch::Generator& generator) {
  const auto obs = flat(r.obs), actions = flat(r.actions), old_log_probs = flat(r.log_probs);
  const auto old_means = flat(r.means), advantages = flat(r.advantages);
  const auto old_values = flat(r.values), targets = flat(r.value_targets);
  const int64_t total = obs.size(0);
  const int64_t batch = total / ppo_.minibatches;
  double surrogate_sum = 0, value_sum = 0, entropy_sum = 0, kl_sum = 0, clip_sum = 0;
  int updates = 0;
  for (int epoch = 0; epoch < ppo_.epochs; ++epoch) {
    const auto order = torch::randperm(total, generator, torch::kLong);
    for (int m = 0; m < ppo_.minibatches; ++m) {
      const auto index = order.slice(0, m * batch, (m + 1) * batch);
      const auto obs_b = obs.index_select(0, index);
      const auto adv_b = advantages.index_select(0, index);

      // policy: clipped surrogate on the probability ratio
      const auto means = policy_->actor->mean(obs_b);
      const double local_kl = mean_kl(old_means.index_select(0, index), r.action_std, means);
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
      const double surrogate_value = surrogate.item<double>(), value = v_loss.item<double>();
      const double entropy_value = entropy.item<double>();
      require_finite(surrogate_value, "the surrogate loss", epoch, m);
      require_finite(value, "the value loss", epoch, m);
      require_finite(entropy_value, "the entropy", epoch, m);
      optimizer_.zero_grad();
      loss.backward();
      // with ranks: one all-reduce of the gradients and the KL, so every rank takes one step
      std::vector<double> shared{local_kl};
      average_gradients(*collective_, policy_->parameters(), shared);
      const double kl = shared[0];
      adapt_learning_rate(kl);
      const double grad_norm =
          torch::nn::utils::clip_grad_norm_(policy_->parameters(), ppo_.max_grad_norm);
      require_finite(grad_norm, "the gradient norm", epoch, m);
      optimizer_.step();

      surrogate_sum += surrogate_value;
      value_sum += value;
      entropy_sum += entropy_value;
      kl_sum += kl;
      clip_sum += ((ratio - 1).abs() > ppo_.clip).to(torch::kFloat).mean().item<double>();
      ++updates;
    }
  }
  require_finite_parameters(*policy_);
  const double n = std::max(updates, 1);
  return {{"surrogate_loss", surrogate_sum / n}, {"value_loss", value_sum / n},
          {"entropy", entropy_sum / n},          {"kl", kl_sum / n},
          {"clip_fraction", clip_sum / n},       {"learning_rate", learning_rate_}};
}

}  // namespace dppo
