// Losses between a quantile critic's prediction and target samples of the return distribution.
//
// pred [B, N]: the critic's N quantile locations, output i standing for the fraction
// tau_hat_i = (2 i + 1) / (2 N) (the quantile losses use that order; the energy distance does not).
// target [B, M]: target samples (SR(lambda)), treated as constants. Each returns a scalar tensor:
// the mean over the batch (and, for the quantile losses, over quantiles and target samples).
// All are exact closed forms from sorted samples, O((N + M) log(N + M)) per row, instead of the
// B x N x M pairwise differences; tests check them against the pairwise definitions.
#pragma once

#include <torch/types.h>

namespace dppo {

// Energy distance 2 E|X - Y| - E|X - X'| - E|Y - Y'| over all pairs (V-statistic, diagonal
// included) between X ~ pred and Y ~ target.
torch::Tensor energy_distance(const torch::Tensor& pred, const torch::Tensor& target);

// Quantile Huber loss (QR-DQN): |tau_hat_i - 1{d < 0}| huber_kappa(d), d = target_j - pred_i,
// huber = d^2 / 2 for |d| <= kappa, kappa (|d| - kappa / 2) beyond; not divided by kappa.
torch::Tensor quantile_huber_loss(const torch::Tensor& pred, const torch::Tensor& target,
                                  double kappa);

// Quantile regression (pinball) loss: |tau_hat_i - 1{d < 0}| |d|.
torch::Tensor quantile_l1_loss(const torch::Tensor& pred, const torch::Tensor& target);

// The last dimension of x sorted ascending, values only and without autograd (radix per row,
// radix_sort.h; rows already ascending are copied): for value targets, which every loss here
// treats as a set.
torch::Tensor sorted_rows(const torch::Tensor& x);

// Rows of `samples` [B, K] resampled with replacement to [B, count].
torch::Tensor resample(const torch::Tensor& samples, int64_t count, torch::Generator& generator);

}  // namespace dppo
