// PPO with a choice of critic: expected value (PPO) or quantiles (DPPO). With quantiles, GAE runs
// on the risk-distorted value V_beta of each sample and the critic learns SR(lambda) targets.
#pragma once

#include <torch/torch.h>

#include "dppo/algo/algorithm.h"
#include "dppo/algo/ppo_config.h"
#include "dppo/algo/rollout.h"
#include "dppo/algo/value_calibration.h"
#include "dppo/distributed/collective.h"
#include "dppo/risk/distortion.h"

namespace dppo {

class Ppo final : public Algorithm {
 public:
  // A rollout of steps_per_env steps of num_envs envs per update; seed drives action noise,
  // minibatch order and the SR(lambda) replacement draws. With ranks, gradients, the KL, the
  // advantages' statistics and the observation normaliser are combined over them.
  Ppo(ActorCritic policy, const PpoConfig& ppo, const CriticConfig& critic, RiskMetric metric,
      int64_t num_envs, int64_t steps_per_env, uint64_t seed,
      std::shared_ptr<Collective> collective = std::make_shared<Collective>());

  torch::Tensor act(const torch::Tensor& raw_obs) override;
  void process_env_step(const EnvStep& step) override;
  UpdateStats update(const torch::Tensor& raw_obs) override;
  ActorCritic& policy() override { return policy_; }
  void save(torch::serialize::OutputArchive& archive) const override;
  void load(torch::serialize::InputArchive& archive) override;
  void reseed(uint64_t seed) override { generator_.set_current_seed(seed); }

  // The parts of update(), for tests and benchmarks:
  // risk value of critic outputs [..., K] under per-sample beta [...] -> [...];
  torch::Tensor risk_values(const torch::Tensor& critic_outputs, const torch::Tensor& beta) const;
  // advantages and value targets of a full rollout;
  void compute_targets(Rollout& rollout, torch::Generator& generator) const;
  // epochs x minibatches of clipped-surrogate and value-loss steps.
  UpdateStats optimize(const Rollout& rollout, torch::Generator& generator);

  double learning_rate() const { return learning_rate_; }
  void set_learning_rate(double lr);

 private:
  torch::Tensor value_loss(const torch::Tensor& pred, const torch::Tensor& old_values,
                           const torch::Tensor& targets, torch::Generator& generator) const;
  double mean_kl(const torch::Tensor& old_means, const torch::Tensor& old_std,
                 const torch::Tensor& means) const;
  void adapt_learning_rate(double kl);

  ActorCritic policy_;
  PpoConfig ppo_;
  CriticConfig critic_;
  RiskMetric metric_;
  torch::optim::Adam optimizer_;
  double learning_rate_;
  torch::Generator generator_;
  Rollout rollout_;
  int64_t step_ = 0;  // next row of the rollout
  std::shared_ptr<Collective> collective_;
  TrainingCalibration calibration_;  // of this rank's envs
};

}  // namespace dppo
