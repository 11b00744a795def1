// The networks of a run: actor and critic sizes, activation, action noise, normalisation.
#pragma once

#include <string>
#include <vector>

namespace dppo {

struct PolicyConfig {
  std::vector<int> actor_hidden = {64, 64};
  std::vector<int> critic_hidden = {64, 64};
  std::string activation = "elu";  // elu | relu | tanh
  double init_noise_std = 1.0;
  double min_noise_std = 0.01;  // log-std is clamped from below at log(min_noise_std)
  bool normalize_observations = true;
  bool critic_sees_beta = false;  // the paper's critic does not: beta enters only via the metric
};

}  // namespace dppo
