#include "dppo/tasks/locomotion/curriculum.h"

#include <algorithm>

namespace dppo {

int next_terrain_level(int level, int rows, double walked, double commanded_speed,
                       double tile_length, double episode_length, Rng& rng) {
  const bool up = walked > 0.5 * tile_length;
  const bool down = !up && walked < 0.5 * commanded_speed * episode_length;
  level += static_cast<int>(up) - static_cast<int>(down);
  if (level >= rows) level = std::uniform_int_distribution<int>(0, rows - 1)(rng);
  return std::max(level, 0);
}

double penalty_factor(const RewardsConfig& config, int64_t steps) {
  const double ramp = std::min(1.0, static_cast<double>(steps) / std::max(1, config.penalty_steps));
  return config.penalty_start + (1.0 - config.penalty_start) * ramp;
}

}  // namespace dppo
