#include "dppo/algo/returns.h"

#include <torch/torch.h>

namespace dppo {

torch::Tensor successor(const torch::Tensor& values, const torch::Tensor& last,
                        const torch::Tensor& at_timeout, const torch::Tensor& timed_out) {
  auto next = torch::cat({values.slice(0, 1), last.unsqueeze(0)}, 0);
  auto mask = timed_out.to(torch::kBool);
  while (mask.dim() < next.dim()) mask = mask.unsqueeze(-1);
  return torch::where(mask, at_timeout, next);
}

torch::Tensor generalized_advantages(const torch::Tensor& rewards, const torch::Tensor& values,
                                     const torch::Tensor& next_values,
                                     const torch::Tensor& terminated, const torch::Tensor& done,
                                     double gamma, double lambda) {
  const int64_t steps = rewards.size(0);
  const auto deltas = rewards + gamma * (1.0 - terminated) * next_values - values;
  const auto carry_on = gamma * lambda * (1.0 - done);
  auto advantages = torch::empty_like(rewards);
  auto running = torch::zeros_like(rewards[0]);
  for (int64_t t = steps - 1; t >= 0; --t) {
    running = deltas[t] + carry_on[t] * running;
    advantages[t] = running;
  }
  return advantages;
}

}  // namespace dppo
