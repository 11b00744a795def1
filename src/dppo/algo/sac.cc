#include "dppo/algo/sac.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "dppo/algo/value_losses.h"
#include "dppo/distributed/data_parallel.h"
#include "dppo/risk/distortion_tensor.h"

namespace dppo {

namespace {

torch::nn::Sequential copy_of(const torch::nn::Sequential& net) {
  return torch::nn::Sequential(std::dynamic_pointer_cast<torch::nn::SequentialImpl>(net->clone()));
}

// An independently initialised network of the same architecture.
torch::nn::Sequential fresh_copy_of(const torch::nn::Sequential& net) {
  auto copy = copy_of(net);
  for (auto& module : copy->modules(/*include_self=*/false)) {
    if (auto* linear = module->as<torch::nn::LinearImpl>()) linear->reset_parameters();
  }
  return copy;
}

void freeze(const torch::nn::Sequential& net) {
  for (auto& p : net->parameters()) p.set_requires_grad(false);
}

std::vector<torch::Tensor> parameters_of(const torch::nn::Sequential& a,
                                         const torch::nn::Sequential& b) {
  auto all = a->parameters();
  for (auto& p : b->parameters()) all.push_back(p);
  return all;
}

void require_finite(double value, const char* term) {
  if (std::isfinite(value)) return;
  throw NumericalError(std::string(term) + " is not finite (" + std::to_string(value) +
                       "); the step was not applied");
}

// Clips the gradient of `parameters` and returns its norm, which must be finite.
void clip_gradient(const std::vector<torch::Tensor>& parameters, double max_norm,
                   const char* term) {
  require_finite(torch::nn::utils::clip_grad_norm_(parameters, max_norm), term);
}

}  // namespace

SquashedSample sample_squashed(const torch::Tensor& mean, const torch::Tensor& log_std,
                               torch::Generator& generator) {
  const auto noise = torch::randn(mean.sizes(), generator);
  const auto x = mean + log_std.exp() * noise;
  const auto gaussian = (-0.5 * noise * noise - log_std - 0.5 * std::log(2 * M_PI)).sum(-1);
  // log(1 - tanh(x)^2) = 2 (log 2 - x - softplus(-2 x)), stable where tanh saturates
  const auto log_jacobian = (2.0 * (std::log(2.0) - x - torch::softplus(-2.0 * x))).sum(-1);
  return {torch::tanh(x), gaussian - log_jacobian};
}

Sac::Sac(ActorCritic policy, const SacConfig& sac, const CriticConfig& critic, RiskMetric metric,
         uint64_t seed, std::shared_ptr<Collective> collective)
    : policy_(std::move(policy)),
      sac_(sac),
      critic_(critic),
      metric_(metric),
      critic2_(fresh_copy_of(policy_->critic)),
      target1_(copy_of(policy_->critic)),
      target2_(copy_of(critic2_)),
      log_alpha_(torch::full({}, std::log(sac.initial_alpha)).set_requires_grad(true)),
      target_entropy_(sac.target_entropy_per_action * policy_->shape().num_actions),
      actor_optimizer_(policy_->actor->parameters(),
                       torch::optim::AdamOptions(sac.actor_learning_rate)),
      critic_optimizer_(parameters_of(policy_->critic, critic2_),
                        torch::optim::AdamOptions(sac.critic_learning_rate)),
      alpha_optimizer_(std::vector<torch::Tensor>{log_alpha_},
                       torch::optim::AdamOptions(std::max(sac.alpha_learning_rate, 1e-12))),
      generator_(at::make_generator<at::CPUGeneratorImpl>(seed)),
      replay_(sac.replay_size, policy_->shape().num_obs, policy_->shape().num_actions),
      refill_target_(
          std::max<int64_t>(sac.batch_size, std::min(sac.learning_starts, sac.replay_size))),
      collective_(std::move(collective)) {
  if (!policy_->shape().squashed()) throw std::invalid_argument("Sac needs a squashed policy");
  freeze(target1_);
  freeze(target2_);
}

std::string Sac::summary() const {
  std::ostringstream out;
  out << "replay: " << replay_.capacity() << " transitions x (2 x " << policy_->shape().num_obs
      << " obs + " << policy_->shape().num_actions << " actions + 2) floats = " << std::fixed;
  out.precision(2);
  out << replay_.bytes() / 1e9 << " GB; updates start at " << refill_target_ << " transitions";
  return out.str();
}

torch::Tensor Sac::beta_of(const torch::Tensor& raw_obs) const {
  const int64_t column = policy_->shape().beta_column;
  return column >= 0 ? raw_obs.select(1, column) : torch::zeros({raw_obs.size(0)});
}

torch::Tensor Sac::risk_value(const torch::Tensor& quantiles, const torch::Tensor& beta) const {
  if (!distributional()) return quantiles.select(1, 0);
  return distorted_value(metric_, quantiles, beta);
}

torch::Tensor Sac::act(const torch::Tensor& raw_obs) {
  torch::NoGradGuard no_grad;
  complete_pending(raw_obs);
  update_normalizer(*collective_, policy_, raw_obs);
  torch::Tensor actions;
  if (collected_ < sac_.learning_starts) {
    actions = 2 * torch::rand({raw_obs.size(0), policy_->shape().num_actions}, generator_) - 1;
  } else {
    const auto [mean, log_std] = policy_->actor->mean_and_log_std(policy_->normalize(raw_obs));
    actions = sample_squashed(mean, log_std, generator_).actions;
  }
  pending_.obs = raw_obs.clone();
  pending_.actions = actions;
  return sac_.action_limit * actions;
}

void Sac::process_env_step(const EnvStep& step) {
  pending_.rewards = step.rewards.clone();
  pending_.terminated = step.terminated.clone();
  pending_ended_ = (step.terminated + step.timed_out).gt(0).unsqueeze(1);
  pending_.next_obs = step.final_obs.clone();
  has_pending_ = true;
}

// The next observation of the pending transition is the envs' current one, except where the
// episode ended (the envs have reset): there it is the true last observation.
void Sac::complete_pending(const torch::Tensor& next_raw_obs) {
  if (!has_pending_) return;
  pending_.next_obs = torch::where(pending_ended_, pending_.next_obs, next_raw_obs);
  replay_.add(pending_);
  collected_ += pending_.obs.size(0);
  has_pending_ = false;
}

torch::Tensor Sac::critic_target(const torch::Tensor& next_obs, const torch::Tensor& rewards,
                                 const torch::Tensor& terminated) {
  torch::NoGradGuard no_grad;
  const auto [mean, log_std] = policy_->actor->mean_and_log_std(next_obs);
  const auto next = sample_squashed(mean, log_std, generator_);
  const auto input = policy_->q_input(next_obs, next.actions);
  const auto z = torch::min(target1_->forward(input), target2_->forward(input));  // per quantile
  const auto soft = z - log_alpha_.exp() * next.log_probs.unsqueeze(1);
  return rewards.unsqueeze(1) + sac_.gamma * (1 - terminated).unsqueeze(1) * soft;
}

torch::Tensor Sac::critic_loss(const torch::Tensor& pred, const torch::Tensor& target) const {
  if (!distributional()) return (pred - target).pow(2).mean();
  return quantile_huber_loss(pred, target, critic_.huber_kappa);
}

double Sac::update_critics(const torch::Tensor& obs, const Transitions& batch,
                           const torch::Tensor& target) {
  const auto input = policy_->q_input(obs, batch.actions);
  const auto loss = critic_loss(policy_->critic->forward(input), target) +
                    critic_loss(critic2_->forward(input), target);
  const double value = loss.item<double>();
  require_finite(value, "the critic loss");
  critic_optimizer_.zero_grad();
  loss.backward();
  average_gradients(*collective_, parameters_of(policy_->critic, critic2_));
  clip_gradient(policy_->critic->parameters(), sac_.max_grad_norm, "the critic 1 gradient norm");
  clip_gradient(critic2_->parameters(), sac_.max_grad_norm, "the critic 2 gradient norm");
  critic_optimizer_.step();
  return value / 2;
}

Sac::ActorStep Sac::update_actor_and_alpha(const torch::Tensor& obs, const torch::Tensor& beta) {
  const auto [mean, log_std] = policy_->actor->mean_and_log_std(obs);
  const auto sample = sample_squashed(mean, log_std, generator_);
  const auto input = policy_->q_input(obs, sample.actions);
  const auto value = torch::min(risk_value(policy_->critic->forward(input), beta),
                                risk_value(critic2_->forward(input), beta));
  const auto alpha = log_alpha_.exp().detach();
  const auto actor_loss = (alpha * sample.log_probs - value).mean();
  ActorStep out{actor_loss.item<double>(), 0, -sample.log_probs.mean().item<double>(),
                value.mean().item<double>()};
  require_finite(out.actor_loss, "the actor loss");
  actor_optimizer_.zero_grad();
  actor_loss.backward();
  average_gradients(*collective_, policy_->actor->parameters());
  clip_gradient(policy_->actor->parameters(), sac_.max_grad_norm, "the actor gradient norm");
  actor_optimizer_.step();
  // temperature: raised while the entropy is below its target, lowered while above
  const auto alpha_loss = -(log_alpha_ * (sample.log_probs.detach() + target_entropy_)).mean();
  out.alpha_loss = alpha_loss.item<double>();
  if (sac_.alpha_learning_rate > 0) {
    alpha_optimizer_.zero_grad();
    alpha_loss.backward();
    average_gradients(*collective_, {log_alpha_});
    alpha_optimizer_.step();
  }
  return out;
}

void Sac::update_targets() {
  torch::NoGradGuard no_grad;
  const auto polyak = [this](const torch::nn::Sequential& online, torch::nn::Sequential& target) {
    const auto from = online->parameters();
    auto to = target->parameters();
    for (size_t i = 0; i < to.size(); ++i) to[i].mul_(sac_.polyak).add_(from[i], 1 - sac_.polyak);
  };
  polyak(policy_->critic, target1_);
  polyak(critic2_, target2_);
}

UpdateStats Sac::gradient_step(const Transitions& batch) {
  const auto obs = policy_->normalize(batch.obs);
  const auto target =
      critic_target(policy_->normalize(batch.next_obs), batch.rewards, batch.terminated);
  const double critic_loss = update_critics(obs, batch, target);
  const ActorStep actor = update_actor_and_alpha(obs, beta_of(batch.obs));
  update_targets();
  return {{"critic_loss", critic_loss},
          {"actor_loss", actor.actor_loss},
          {"alpha_loss", actor.alpha_loss},
          {"entropy", actor.entropy},
          {"q_value", actor.value}};
}

UpdateStats Sac::update(const torch::Tensor& raw_obs) {
  {
    torch::NoGradGuard no_grad;
    complete_pending(raw_obs);
  }
  UpdateStats totals;
  const bool learning = replay_.size() >= refill_target_;
  for (int step = 0; learning && step < sac_.gradient_steps; ++step) {
    const UpdateStats stats = gradient_step(replay_.sample(sac_.batch_size, generator_));
    if (totals.empty()) totals.assign(stats.size(), {"", 0.0});
    for (size_t i = 0; i < stats.size(); ++i) {
      totals[i].first = stats[i].first;
      totals[i].second += stats[i].second / sac_.gradient_steps;
    }
  }
  require_finite_parameters(*policy_);
  require_finite_parameters(*critic2_, "critic2.");
  totals.emplace_back("alpha", alpha());
  totals.emplace_back("replay_size", static_cast<double>(replay_.size()));
  totals.emplace_back("gradient_steps", learning ? sac_.gradient_steps : 0);
  return totals;
}

// The networks and optimisers of a checkpoint, by key; Self is Sac or const Sac.
template <typename Self, typename Visit>
void Sac::for_each_part(Self& self, Visit&& visit) {
  visit("policy", *self.policy_);
  visit("critic2", *self.critic2_);
  visit("target_critic1", *self.target1_);
  visit("target_critic2", *self.target2_);
  visit("actor_optimizer", self.actor_optimizer_);
  visit("critic_optimizer", self.critic_optimizer_);
  visit("alpha_optimizer", self.alpha_optimizer_);
}

void Sac::save(torch::serialize::OutputArchive& archive) const {
  for_each_part(*this, [&archive](const std::string& key, const auto& part) {
    torch::serialize::OutputArchive part_archive;
    part.save(part_archive);
    archive.write(key, part_archive);
  });
  archive.write("log_alpha", log_alpha_.detach());
  archive.write("generator", generator_.get_state());
  archive.write("collected", torch::tensor(collected_));
}

void Sac::load(torch::serialize::InputArchive& archive) {
  for_each_part(*this, [&archive](const std::string& key, auto& part) {
    if constexpr (std::is_base_of_v<torch::nn::Module, std::decay_t<decltype(part)>>) {
      load_module_checked(archive, key, part);
    } else {
      torch::serialize::InputArchive part_archive;
      archive.read(key, part_archive);
      part.load(part_archive);
    }
  });
  torch::Tensor log_alpha, generator_state, collected;
  archive.read("log_alpha", log_alpha);
  archive.read("generator", generator_state);
  archive.read("collected", collected);
  {
    torch::NoGradGuard no_grad;
    log_alpha_.copy_(log_alpha);
  }
  generator_.set_state(generator_state);
  collected_ = collected.item<int64_t>();
  // the replay buffer is not checkpointed (it is GBs): it refills with the policy's actions
  replay_.clear();
  has_pending_ = false;
  std::fprintf(stderr,
               "note: the replay buffer is not in checkpoints: resumed with it empty (%lld "
               "transitions were collected); updates resume once it holds %lld again\n",
               static_cast<long long>(collected_), static_cast<long long>(refill_target_));
}

}  // namespace dppo
