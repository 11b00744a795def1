#include "dppo/algo/sr_lambda.h"

#include <torch/torch.h>

namespace dppo {

torch::Tensor sr_lambda_targets(const torch::Tensor& rewards, const torch::Tensor& samples,
                                const torch::Tensor& next_samples, const torch::Tensor& terminated,
                                const torch::Tensor& done, double gamma, double lambda,
                                torch::Generator& generator) {
  TORCH_CHECK(samples.dim() == 3 && samples.sizes() == next_samples.sizes(),
              "sr_lambda_targets: samples and next_samples must both be [T, E, M]");
  const int64_t steps = samples.size(0);
  auto targets = torch::empty_like(samples);
  auto carry = next_samples[steps - 1];
  for (int64_t t = steps - 1; t >= 0; --t) {
    const auto ended = done[t].to(torch::kBool).unsqueeze(-1);
    const auto alive = (1.0 - terminated[t]).unsqueeze(-1);
    const auto boot = torch::where(ended, next_samples[t], carry) * alive;
    const auto target = rewards[t].unsqueeze(-1) + gamma * boot;
    targets[t] = target;
    if (lambda >= 1.0) {
      carry = target;
    } else if (lambda <= 0.0) {
      carry = samples[t];
    } else {
      const auto keep = torch::rand(target.sizes(), generator, target.options()) < lambda;
      carry = torch::where(keep, target, samples[t]);
    }
  }
  return targets;
}

}  // namespace dppo
