// SR(lambda) sample-replacement value targets for a distributional critic (GMAC, Nam et al. 2021).
#pragma once

#include <torch/types.h>

namespace dppo {

// Target samples [T, E, M] of the return distribution at every step of a rollout.
// Backwards in time, a set of M samples is discounted and shifted by the reward; then each sample
// is replaced, with probability 1 - lambda, by the critic's own sample at that state:
//   boot_t   = done_t ? (1 - terminated_t) next_samples_t : carry_{t+1}
//   target_t = r_t + gamma boot_t
//   carry_t  = u < lambda ? target_t : samples_t            (u ~ U(0, 1) per sample)
// with carry_T = next_samples_{T-1}. lambda = 0 gives 1-step targets, lambda = 1 the discounted
// return to the rollout or episode end, bootstrapped there.
//   rewards, terminated, done [T, E]; samples (Z(s_t)), next_samples (Z of the successor, see
//   returns.h) [T, E, M].
torch::Tensor sr_lambda_targets(const torch::Tensor& rewards, const torch::Tensor& samples,
                                const torch::Tensor& next_samples, const torch::Tensor& terminated,
                                const torch::Tensor& done, double gamma, double lambda,
                                torch::Generator& generator);

}  // namespace dppo
