#include "dppo/tasks/locomotion/contacts.h"

#include <algorithm>
#include <cmath>

namespace dppo {

void ContactTracker::reset() {
  air_time_ = {};
  last_contact_ = {};
}

bool ContactTracker::read(const mjModel* model, mjData* data, const RobotIndex& index,
                          const RewardsConfig& rewards, double policy_dt, RewardState& state) {
  std::array<bool, kNumFeet> contact{};
  bool base_contact = false;
  state.collision_cost = 0;
  state.collision_points = state.collision_bodies = 0;
  std::array<int, 2 * kNumFeet> touched{};  // the penalised geoms (a thigh and a shank per leg)
  for (int i = 0; i < data->ncon; ++i) {
    const mjContact& c = data->contact[i];
    const int robot_geom = index.kind[c.geom1] == GeomKind::kTerrain ? c.geom2 : c.geom1;
    mjtNum force[6];
    mj_contactForce(model, data, i, force);
    switch (index.kind[robot_geom]) {
      case GeomKind::kBase:
        base_contact = true;
        break;
      case GeomKind::kPenalized: {
        const double f = std::sqrt(force[0] * force[0] + force[1] * force[1] + force[2] * force[2]);
        if (f > 0.1) {
          state.collision_cost +=
              std::min(1.0 + f / rewards.collision_force, rewards.collision_max);
          ++state.collision_points;
          const auto end = touched.begin() + state.collision_bodies;
          if (std::find(touched.begin(), end, robot_geom) == end &&
              state.collision_bodies < static_cast<int>(touched.size())) {
            touched[state.collision_bodies++] = robot_geom;
          }
        }
        break;
      }
      case GeomKind::kFoot:
        if (force[0] > 1.0) contact[index.foot_of[robot_geom]] = true;
        break;
      default:
        break;
    }
  }
  for (int f = 0; f < kNumFeet; ++f) {
    const bool filtered = contact[f] || last_contact_[f];
    last_contact_[f] = contact[f];
    air_time_[f] += policy_dt;
    state.touchdown_air_time[f] = filtered && air_time_[f] > policy_dt ? air_time_[f] : 0.0;
    if (filtered) air_time_[f] = 0.0;
  }
  return base_contact;
}

}  // namespace dppo
