// SAC and DSAC on vectorised envs. One implementation: SAC is DSAC with one quantile and the
// squared error. Twin critics Q1 (the policy's critic) and Q2 with Polyak-averaged targets; the
// target of both is r + gamma (1 - terminated) (min(Z1', Z2') - alpha log pi(a' | s')), the
// minimum taken per quantile, with a' drawn from the current actor at s' (timeouts bootstrap:
// s' is the true last observation). The actor minimises alpha log pi - min(rho(Z1), rho(Z2)),
// rho the risk metric under each sample's beta (the mean when risk-neutral), so DSAC is risk-aware
// like DPPO; the temperature alpha is tuned toward the target entropy.
#pragma once

#include <torch/torch.h>

#include <string>

#include "dppo/algo/algorithm.h"
#include "dppo/algo/critic_config.h"
#include "dppo/algo/replay_buffer.h"
#include "dppo/algo/sac_config.h"
#include "dppo/distributed/collective.h"
#include "dppo/risk/distortion.h"

namespace dppo {

// Squashed Gaussian draws: u = tanh(x), x ~ N(mean, exp(log_std)), and log pi(u), the density
// of u on [-1, 1]^A (the change of variables subtracts sum log(1 - tanh(x)^2)).
struct SquashedSample {
  torch::Tensor actions;    // [B, A] in [-1, 1]
  torch::Tensor log_probs;  // [B]
};
SquashedSample sample_squashed(const torch::Tensor& mean, const torch::Tensor& log_std,
                               torch::Generator& generator);

class Sac final : public Algorithm {
 public:
  // policy: a squashed policy (shape.action_limit > 0) whose critic has 1 (SAC) or N (DSAC)
  // outputs; critic supplies the quantile Huber kappa; metric is DSAC's risk metric.
  // (the replay buffer takes any number of envs per step). With ranks, each keeps its own replay
  // and the gradients of every step and the observation normaliser are combined over them.
  Sac(ActorCritic policy, const SacConfig& sac, const CriticConfig& critic, RiskMetric metric,
      uint64_t seed, std::shared_ptr<Collective> collective = std::make_shared<Collective>());

  torch::Tensor act(const torch::Tensor& raw_obs) override;
  void process_env_step(const EnvStep& step) override;
  UpdateStats update(const torch::Tensor& raw_obs) override;
  ActorCritic& policy() override { return policy_; }
  void save(torch::serialize::OutputArchive& archive) const override;
  void load(torch::serialize::InputArchive& archive) override;
  void reseed(uint64_t seed) override { generator_.set_current_seed(seed); }
  std::string summary() const override;

  // The parts of update(), for tests:
  // the critics' target [B, K] for sampled transitions (normalised obs);
  torch::Tensor critic_target(const torch::Tensor& next_obs, const torch::Tensor& rewards,
                              const torch::Tensor& terminated);
  // one gradient step of critics, actor and temperature, then the Polyak update;
  UpdateStats gradient_step(const Transitions& batch);
  void update_targets();
  double alpha() const { return log_alpha_.exp().item<double>(); }
  double target_entropy() const { return target_entropy_; }
  const torch::nn::Sequential& target_critic(int i) const { return i == 0 ? target1_ : target2_; }
  const torch::nn::Sequential& critic(int i) const { return i == 0 ? policy_->critic : critic2_; }
  ReplayBuffer& replay() { return replay_; }
  torch::Generator& generator() { return generator_; }

 private:
  template <typename Self, typename Visit>
  static void for_each_part(Self& self, Visit&& visit);
  bool distributional() const { return policy_->shape().critic_outputs > 1; }
  torch::Tensor beta_of(const torch::Tensor& raw_obs) const;
  torch::Tensor risk_value(const torch::Tensor& quantiles, const torch::Tensor& beta) const;
  torch::Tensor critic_loss(const torch::Tensor& pred, const torch::Tensor& target) const;
  void complete_pending(const torch::Tensor& next_raw_obs);
  double update_critics(const torch::Tensor& obs, const Transitions& batch,
                        const torch::Tensor& target);
  struct ActorStep {
    double actor_loss, alpha_loss, entropy, value;
  };
  ActorStep update_actor_and_alpha(const torch::Tensor& obs, const torch::Tensor& beta);

  ActorCritic policy_;  // actor, Q1 and the normaliser: what eval and export use
  SacConfig sac_;
  CriticConfig critic_;
  RiskMetric metric_;
  torch::nn::Sequential critic2_, target1_, target2_;
  torch::Tensor log_alpha_;
  double target_entropy_;
  torch::optim::Adam actor_optimizer_, critic_optimizer_, alpha_optimizer_;
  torch::Generator generator_;
  ReplayBuffer replay_;
  int64_t collected_ = 0;      // transitions collected over the run (restored on resume)
  int64_t refill_target_ = 0;  // replay rows needed before updates (re)start
  // the transition of the last act(), completed by the next observation
  Transitions pending_;
  torch::Tensor pending_ended_;
  bool has_pending_ = false;
  std::shared_ptr<Collective> collective_;
};

}  // namespace dppo
