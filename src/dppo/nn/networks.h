// Networks of the actor-critic: MLP, Gaussian actor, critic (1 output = expected value, N outputs =
// quantiles) and the empirical observation normaliser.
#pragma once

#include <torch/torch.h>

#include <string>
#include <utility>
#include <vector>

namespace dppo {

// Linear layers with `activation` between them ("elu", "relu", "tanh"); no activation at the end.
torch::nn::Sequential make_mlp(int64_t inputs, const std::vector<int>& hidden, int64_t outputs,
                               const std::string& activation);

// Running mean and variance of observations with a sample count (Chan et al. parallel update).
class EmpiricalNormalizerImpl : public torch::nn::Module {
 public:
  explicit EmpiricalNormalizerImpl(int64_t size, double epsilon = 1e-2);
  void update(const torch::Tensor& batch);  // batch [B, size]
  // the statistics of n more samples of mean `batch_mean` and population variance `batch_var`
  void merge(int64_t n, const torch::Tensor& batch_mean, const torch::Tensor& batch_var);
  torch::Tensor forward(const torch::Tensor& x) const;
  const torch::Tensor& mean() const { return mean_; }
  const torch::Tensor& var() const { return var_; }
  int64_t count() const { return count_.item<int64_t>(); }
  double epsilon() const { return epsilon_; }

 private:
  double epsilon_;
  torch::Tensor mean_, var_, count_;
};
TORCH_MODULE(EmpiricalNormalizer);

// Diagonal Gaussian over actions with a clamped log-std: state-independent (a parameter, PPO) or
// state-dependent (SAC: the net's last layer has a second head of `actions` log-std outputs, so
// its first `actions` rows are the mean).
class GaussianActorImpl : public torch::nn::Module {
 public:
  GaussianActorImpl(int64_t inputs, int64_t actions, const std::vector<int>& hidden,
                    const std::string& activation, double init_std, double min_std,
                    bool state_dependent_std = false);
  torch::Tensor mean(const torch::Tensor& obs);  // [B, actions]
  // mean and clamped log-std [B, actions] each, from one pass (state-dependent std only)
  std::pair<torch::Tensor, torch::Tensor> mean_and_log_std(const torch::Tensor& obs);
  const torch::nn::Sequential& net() const { return net_; }
  bool state_dependent_std() const { return state_dependent_; }
  int64_t actions() const { return actions_; }
  torch::Tensor std() const;  // [actions], state-independent std only
  torch::Tensor log_prob(const torch::Tensor& mean, const torch::Tensor& actions) const;  // [B]
  torch::Tensor entropy() const;                                                          // []

 private:
  torch::nn::Sequential net_{nullptr};
  torch::Tensor log_std_;
  int64_t actions_;
  bool state_dependent_;
  double min_log_std_;
};
TORCH_MODULE(GaussianActor);

}  // namespace dppo
