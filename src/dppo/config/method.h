// The method of a config as the tables name it, and the betas the paper reports for it.
#pragma once

#include <string>
#include <vector>

#include "dppo/config/train_config.h"

namespace dppo {

// ppo1 / ppo2 for the reward-shaping baselines, else the algorithm's names in
// algo/algorithm_traits.h: "ppo", "sac", "dppo-<metric>", "dsac-<metric>".
std::string algorithm_name(const TrainConfig& config);
// The betas the paper reports for a method: its risk metric's (wang {-1.5, -0.5, 0, 0.5, 1.5},
// cvar {0.1, 0.5, 1}) or its reward-shaping baseline's (ppo1 {0, 0.5, 1, 1.5, 2}, ppo2 {-0.25,
// -0.125, 0, 0.125, 0.25}).
std::vector<double> default_sweep_betas(const TrainConfig& config);

}  // namespace dppo
