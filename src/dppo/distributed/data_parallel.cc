#include "dppo/distributed/data_parallel.h"

#include <cstdio>

namespace dppo {

void average_gradients(Collective& collective, const std::vector<torch::Tensor>& parameters,
                       std::vector<double>& scalars) {
  if (collective.alone()) return;
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> parts;
  parts.reserve(parameters.size() + 1);
  for (const auto& p : parameters) {
    // a parameter the loss did not reach has no gradient yet: zeros keep the ranks in step
    if (!p.grad().defined()) p.mutable_grad() = torch::zeros_like(p);
    parts.push_back(p.grad());
  }
  parts.push_back(torch::tensor(std::vector<float>(scalars.begin(), scalars.end())));
  collective.sum(parts);
  const double n = collective.size();
  for (size_t i = 0; i < parameters.size(); ++i) {
    parameters[i].mutable_grad().copy_(parts[i] / n);
  }
  const auto averaged = parts.back().to(torch::kFloat64) / n;
  for (size_t i = 0; i < scalars.size(); ++i) scalars[i] = averaged[i].item<double>();
}

torch::Tensor normalize_over_ranks(Collective& collective, const torch::Tensor& x) {
  if (collective.alone()) return (x - x.mean()) / (x.std() + 1e-8);
  const auto values = x.to(torch::kFloat64);
  auto moments = torch::stack({torch::tensor(static_cast<double>(x.numel()), torch::kFloat64),
                               values.sum(), values.pow(2).sum()});
  collective.sum({moments});
  const double n = moments[0].item<double>();
  const double mean = moments[1].item<double>() / n;
  const double var = std::max(0.0, (moments[2].item<double>() - n * mean * mean) / (n - 1));
  return (x - mean) / (std::sqrt(var) + 1e-8);
}

void update_normalizer(Collective& collective, ActorCritic& policy, const torch::Tensor& raw_obs) {
  if (collective.alone() || !policy->normalizes()) {
    policy->update_normalizer(raw_obs);
    return;
  }
  torch::NoGradGuard no_grad;
  const auto obs = raw_obs.to(torch::kFloat64);
  auto count = torch::tensor({static_cast<double>(obs.size(0))}, torch::kFloat64);
  auto sums = obs.sum(0), squares = obs.pow(2).sum(0);
  collective.sum({count, sums, squares});
  const double n = count.item<double>();
  const auto mean = sums / n;
  const auto var = (squares / n - mean.pow(2)).clamp_min(0);
  policy->normalizer->merge(static_cast<int64_t>(n), mean.to(torch::kFloat32),
                            var.to(torch::kFloat32));
}

uint64_t fingerprint(const torch::nn::Module& module) {
  uint64_t hash = 1469598103934665603ull;  // FNV-1a
  const auto mix = [&](const torch::Tensor& t) {
    const auto c = t.contiguous();
    const auto* bytes = static_cast<const uint8_t*>(c.data_ptr());
    for (size_t i = 0, n = c.numel() * c.element_size(); i < n; ++i) {
      hash = (hash ^ bytes[i]) * 1099511628211ull;
    }
  };
  for (const auto& p : module.parameters()) mix(p);
  for (const auto& b : module.buffers()) mix(b);
  return hash;
}

void require_identical(Collective& collective, uint64_t value, const std::string& what) {
  if (collective.alone()) return;
  // max of the value and of its complement: equal everywhere iff max == min
  auto both = torch::tensor({static_cast<int64_t>(value), static_cast<int64_t>(~value)});
  collective.max({both});
  if (both[0].item<int64_t>() == ~both[1].item<int64_t>()) return;
  char text[64];
  std::snprintf(text, sizeof text, " (this rank's fingerprint %016llx)",
                static_cast<unsigned long long>(value));
  throw RankLost("rank " + std::to_string(collective.rank()) + ": " + what +
                 " differ across ranks" + text);
}

}  // namespace dppo
