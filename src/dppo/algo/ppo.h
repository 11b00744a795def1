// PPO with a choice of critic: expected value (PPO) or quantiles (DPPO). With quantiles, GAE runs
// on the risk-distorted value V_beta of each sample and the critic learns SR(lambda) targets.
#pragma once

#include <torch/torch.h>

#include "dppo/algo/rollout.h"
#include "dppo/config/train_config.h"
#include "dppo/nn/actor_critic.h"

namespace dppo {

struct UpdateStats {
  double surrogate_loss = 0;
  double value_loss = 0;
  double entropy = 0;
  double kl = 0;
  double learning_rate = 0;
  double clip_fraction = 0;
};

class Ppo {
 public:
  Ppo(ActorCritic policy, const TrainConfig& config);

  // Risk value of critic outputs [..., K] under per-sample beta [...] -> [...].
  torch::Tensor risk_values(const torch::Tensor& critic_outputs, const torch::Tensor& beta) const;
  // Advantages and value targets of a full rollout.
  void compute_targets(Rollout& rollout, torch::Generator& generator) const;
  // Epochs x minibatches of clipped-surrogate and value-loss steps.
  UpdateStats update(const Rollout& rollout, torch::Generator& generator);

  torch::optim::Adam& optimizer() { return optimizer_; }
  double learning_rate() const { return learning_rate_; }
  void set_learning_rate(double lr);

 private:
  torch::Tensor value_loss(const torch::Tensor& pred, const torch::Tensor& old_values,
                           const torch::Tensor& targets, torch::Generator& generator) const;
  void adapt_learning_rate(const torch::Tensor& old_means, const torch::Tensor& old_std,
                           const torch::Tensor& means, double& kl_out);

  ActorCritic policy_;
  PpoConfig ppo_;
  CriticConfig critic_;
  RiskMetric metric_;
  bool distributional_;
  torch::optim::Adam optimizer_;
  double learning_rate_;
};

}  // namespace dppo
