// The algorithm of a config (algorithm = ppo | sac | dsac) on envs of a spec, and the shape of its
// policy: the one place that maps a config onto the classes.
#pragma once

#include <memory>

#include "dppo/algo/algorithm.h"
#include "dppo/config/train_config.h"
#include "dppo/distributed/collective.h"
#include "dppo/env/vec_env.h"

namespace dppo {

PolicyShape policy_shape(const TrainConfig& config, const EnvSpec& spec);

// The discount the config's algorithm learns with (ppo.gamma, or sac.gamma off-policy): what an
// evaluation of its critic compares returns with.
double discount(const TrainConfig& config);

// With ranks, each rank's algorithm draws its own random stream (rank_seed) and combines its
// learning with the others' through `collective`.
std::unique_ptr<Algorithm> make_algorithm(
    const TrainConfig& config, const EnvSpec& spec, int64_t num_envs,
    std::shared_ptr<Collective> collective = std::make_shared<Collective>());

}  // namespace dppo
