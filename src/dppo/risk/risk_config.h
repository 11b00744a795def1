// The risk section of a run: the metric applied to the value distribution and the range of beta
// sampled with the command.
#pragma once

#include <vector>

#include "dppo/risk/distortion.h"

namespace dppo {

struct RiskConfig {
  RiskMetric metric = RiskMetric::kWang;
  // training range of beta, sampled uniformly per env with the command; empty = the metric's
  // default (wang [-1.5, 1.5], cvar (0, 1])
  std::vector<double> beta_range;

  BetaRange range() const {
    if (beta_range.size() == 2) return {beta_range[0], beta_range[1]};
    return default_training_range(metric);
  }
};

}  // namespace dppo
