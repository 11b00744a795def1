// The locomotion observation, as legged_gym's: scaled base velocities, projected gravity,
// command, joint state, last action and (rough terrain) the height scan, then beta.
#pragma once

#include <array>
#include <span>

#include "dppo/env/vec_env.h"
#include "dppo/tasks/locomotion/locomotion_config.h"
#include "dppo/tasks/locomotion/robot.h"
#include "dppo/tasks/locomotion/terrain.h"

namespace dppo {

constexpr int kProprioceptiveObs = 48;
// legged_gym's observation scales (an observation is value x scale, clipped to +-kClip)
constexpr double kLinVelScale = 2.0, kAngVelScale = 0.25, kJointVelScale = 0.05;
constexpr double kHeightScale = 5.0, kClip = 100.0;
constexpr int kScanX = 17, kScanY = 11;  // x -0.8..0.8, y -0.5..0.5, 0.1 m apart
constexpr int kHeightScanPoints = kScanX * kScanY;

// Observation size: 48 (+ 187 height scan) + 1 (beta, the last column).
int locomotion_num_obs(bool height_scan);

struct ObservationInput {
  std::array<double, 3> lin_vel{}, ang_vel{}, gravity{};  // base frame
  std::array<double, 3> command{};                        // vx, vy, yaw rate
  std::array<double, kNumJoints> joint_offset{}, joint_vel{}, actions{};
  std::array<double, 3> base_position{};
  double yaw = 0;
  double beta = 0;
};

// The height scan: terrain heights on the yaw-rotated grid around the base, as
// clip(base_z - 0.5 - h, -1, 1). out: [kHeightScanPoints], x-major.
void height_scan(const HeightField& field, const ObservationInput& in, float* out);

// Writes the observation into out (size locomotion_num_obs); noise (uniform, times the scales)
// where `noise` is enabled and rng is given.
void write_observation(const ObservationInput& in, const HeightField* field,
                       const NoiseConfig& noise, Rng* rng, std::span<float> out);

}  // namespace dppo
