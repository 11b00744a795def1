// The two curricula of the task: legged_gym's terrain levels (robots move up after walking half
// a tile, down after walking less than half the commanded distance, to a random level past the
// top one) and the paper's rising joint-motion / torque penalties.
#pragma once

#include <cstdint>

#include "dppo/env/vec_env.h"
#include "dppo/tasks/locomotion/locomotion_config.h"

namespace dppo {

// The level an episode that walked `walked` m under a command of `commanded_speed` m/s leads to.
int next_terrain_level(int level, int rows, double walked, double commanded_speed,
                       double tile_length, double episode_length, Rng& rng);

// The factor on the curriculum penalties after `steps` policy steps of an env: from
// penalty_start to 1 over penalty_steps.
double penalty_factor(const RewardsConfig& config, int64_t steps);

}  // namespace dppo
