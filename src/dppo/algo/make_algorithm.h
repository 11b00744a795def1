// The algorithm of a config (algorithm = ppo | sac | dsac) on envs of a spec, and the shape of its
// policy: the one place that maps a config onto the classes.
#pragma once

#include <memory>

#include "dppo/algo/algorithm.h"
#include "dppo/config/train_config.h"
#include "dppo/env/vec_env.h"

namespace dppo {

PolicyShape policy_shape(const TrainConfig& config, const EnvSpec& spec);

std::unique_ptr<Algorithm> make_algorithm(const TrainConfig& config, const EnvSpec& spec,
                                          int64_t num_envs);

}  // namespace dppo
