// Batched distortion risk metrics: one beta per row, as needed inside GAE.
#pragma once

#include <torch/types.h>

#include "dppo/risk/distortion.h"

namespace dppo {

// The most quantiles a distortion is computed for.
constexpr int kMaxQuantiles = 1 << 20;

// Weights of n sorted quantiles for each beta: beta [B] -> [B, n] (float64, rows sum to 1).
// Throws std::invalid_argument for n outside [1, kMaxQuantiles], a beta of more than one
// dimension, or a beta that is not finite or outside the metric's valid range.
torch::Tensor distortion_weights(RiskMetric metric, const torch::Tensor& beta, int n);

// Risk value of each row of quantiles [B, N] (any order) under its own beta [B] -> [B]; throws
// std::invalid_argument unless beta has exactly B values (and as distortion_weights).
torch::Tensor distorted_value(RiskMetric metric, const torch::Tensor& quantiles,
                              const torch::Tensor& beta);

}  // namespace dppo
