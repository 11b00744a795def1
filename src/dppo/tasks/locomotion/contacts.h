// Contacts of the robot with the terrain after a policy step: base contact (ends the episode),
// thigh and shank contacts (cost by impact force, the paper's collision penalty) and the feet's
// air times (legged_gym's feet_air_time reward, with its contact filter over two steps).
#pragma once

#include <array>

#include "dppo/tasks/locomotion/locomotion_config.h"
#include "dppo/tasks/locomotion/rewards.h"
#include "dppo/tasks/locomotion/robot.h"

namespace dppo {

class ContactTracker {
 public:
  void reset();
  // Reads the contacts at the last sim step into state (collision_cost, touchdown_air_time);
  // returns whether the base touched the terrain.
  bool read(const mjModel* model, mjData* data, const RobotIndex& index,
            const RewardsConfig& rewards, double policy_dt, RewardState& state);

 private:
  std::array<double, kNumFeet> air_time_{};
  std::array<bool, kNumFeet> last_contact_{};
};

}  // namespace dppo
