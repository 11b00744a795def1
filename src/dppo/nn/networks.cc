#include "dppo/nn/networks.h"

#include <cmath>
#include <stdexcept>

namespace dppo {

namespace {
constexpr double kMaxLogStd = 2.0;  // a state-dependent std above e^2 only saturates the tanh
}  // namespace

torch::nn::Sequential make_mlp(int64_t inputs, const std::vector<int>& hidden, int64_t outputs,
                               const std::string& activation) {
  torch::nn::Sequential net;
  int64_t width = inputs;
  for (int h : hidden) {
    net->push_back(torch::nn::Linear(width, h));
    if (activation == "elu") {
      net->push_back(torch::nn::ELU());
    } else if (activation == "relu") {
      net->push_back(torch::nn::ReLU());
    } else if (activation == "tanh") {
      net->push_back(torch::nn::Tanh());
    } else {
      throw std::invalid_argument("unknown activation '" + activation + "'");
    }
    width = h;
  }
  net->push_back(torch::nn::Linear(width, outputs));
  return net;
}

EmpiricalNormalizerImpl::EmpiricalNormalizerImpl(int64_t size, double epsilon) : epsilon_(epsilon) {
  mean_ = register_buffer("mean", torch::zeros({size}));
  var_ = register_buffer("var", torch::ones({size}));
  count_ = register_buffer("count", torch::zeros({}, torch::kLong));
}

void EmpiricalNormalizerImpl::update(const torch::Tensor& batch) {
  torch::NoGradGuard no_grad;
  merge(batch.size(0), batch.mean(0), batch.var(0, /*unbiased=*/false));
}

void EmpiricalNormalizerImpl::merge(int64_t n, const torch::Tensor& batch_mean,
                                    const torch::Tensor& batch_var) {
  torch::NoGradGuard no_grad;
  const int64_t total = count() + n;
  const double weight = static_cast<double>(n) / static_cast<double>(total);
  const auto delta = batch_mean - mean_;
  // merged mean and (population) variance of the old samples and the batch
  mean_.add_(delta * weight);
  var_.copy_(var_ * (1 - weight) + batch_var * weight + delta * delta * weight * (1 - weight));
  count_.fill_(total);
}

torch::Tensor EmpiricalNormalizerImpl::forward(const torch::Tensor& x) const {
  return (x - mean_) / (var_.sqrt() + epsilon_);
}

GaussianActorImpl::GaussianActorImpl(int64_t inputs, int64_t actions,
                                     const std::vector<int>& hidden, const std::string& activation,
                                     double init_std, double min_std, bool state_dependent_std)
    : actions_(actions),
      state_dependent_(state_dependent_std),
      min_log_std_(std::log(std::max(min_std, 1e-8))) {
  net_ = register_module(
      "net", make_mlp(inputs, hidden, state_dependent_ ? 2 * actions : actions, activation));
  if (!state_dependent_) {
    log_std_ = register_parameter("log_std", torch::full({actions}, std::log(init_std)));
    return;
  }
  // the log-std head starts at log(init_std) everywhere: zero weights, bias log(init_std)
  torch::NoGradGuard no_grad;
  auto* last = net_->ptr(net_->size() - 1)->as<torch::nn::LinearImpl>();
  last->weight.slice(0, actions).zero_();
  last->bias.slice(0, actions).fill_(std::log(init_std));
}

torch::Tensor GaussianActorImpl::mean(const torch::Tensor& obs) {
  const auto out = net_->forward(obs);
  return state_dependent_ ? out.slice(-1, 0, actions_) : out;
}

std::pair<torch::Tensor, torch::Tensor> GaussianActorImpl::mean_and_log_std(
    const torch::Tensor& obs) {
  if (!state_dependent_) throw std::logic_error("mean_and_log_std: the std is state-independent");
  const auto out = net_->forward(obs);
  return {out.slice(-1, 0, actions_), out.slice(-1, actions_).clamp(min_log_std_, kMaxLogStd)};
}

torch::Tensor GaussianActorImpl::std() const {
  if (state_dependent_) throw std::logic_error("std(): the std is state-dependent");
  return torch::clamp_min(log_std_, min_log_std_).exp();
}

torch::Tensor GaussianActorImpl::log_prob(const torch::Tensor& mean,
                                          const torch::Tensor& actions) const {
  const auto log_std = torch::clamp_min(log_std_, min_log_std_);
  const auto z = (actions - mean) / log_std.exp();
  return (-0.5 * z * z - log_std - 0.5 * std::log(2 * M_PI)).sum(-1);
}

torch::Tensor GaussianActorImpl::entropy() const {
  const auto log_std = torch::clamp_min(log_std_, min_log_std_);
  return (log_std + 0.5 * std::log(2 * M_PI * M_E)).sum();
}

}  // namespace dppo
