// Batched distortion risk metrics: one beta per row, as needed inside GAE.
#pragma once

#include <torch/types.h>

#include "dppo/risk/distortion.h"

namespace dppo {

// Weights of n sorted quantiles for each beta: beta [B] -> [B, n] (float64, rows sum to 1).
torch::Tensor distortion_weights(RiskMetric metric, const torch::Tensor& beta, int n);

// Risk value of each row of quantiles [B, N] (any order) under its own beta [B] -> [B].
torch::Tensor distorted_value(RiskMetric metric, const torch::Tensor& quantiles,
                              const torch::Tensor& beta);

}  // namespace dppo
