#include "dppo/tasks/locomotion/observation.h"

#include <algorithm>
#include <cmath>

namespace dppo {

namespace {

struct Writer {
  std::span<float> out;
  const NoiseConfig& noise;
  Rng* rng;
  size_t at = 0;

  // value x scale plus uniform noise in +-(noise_scale x level x scale)
  void put(double value, double scale, double noise_scale) {
    double x = value * scale;
    if (rng && noise.enabled && noise_scale > 0) {
      std::uniform_real_distribution<double> unit(-1.0, 1.0);
      x += unit(*rng) * noise_scale * noise.level * scale;
    }
    out[at++] = static_cast<float>(std::clamp(x, -kClip, kClip));
  }
  template <size_t N>
  void put(const std::array<double, N>& values, double scale, double noise_scale) {
    for (double v : values) put(v, scale, noise_scale);
  }
};

}  // namespace

int locomotion_num_obs(bool height_scan) {
  return kProprioceptiveObs + (height_scan ? kHeightScanPoints : 0) + 1;
}

void height_scan(const HeightField& field, const ObservationInput& in, float* out) {
  const double c = std::cos(in.yaw), s = std::sin(in.yaw);
  int k = 0;
  for (int i = 0; i < kScanX; ++i) {
    const double px = -0.8 + 0.1 * i;
    for (int j = 0; j < kScanY; ++j) {
      const double py = -0.5 + 0.1 * j;
      const double x = in.base_position[0] + c * px - s * py;
      const double y = in.base_position[1] + s * px + c * py;
      const double h = field.height_at(x, y);
      out[k++] = static_cast<float>(std::clamp(in.base_position[2] - 0.5 - h, -1.0, 1.0));
    }
  }
}

void write_observation(const ObservationInput& in, const HeightField* field,
                       const NoiseConfig& noise, Rng* rng, std::span<float> out) {
  Writer w{out, noise, rng};
  w.put(in.lin_vel, kLinVelScale, noise.lin_vel);
  w.put(in.ang_vel, kAngVelScale, noise.ang_vel);
  w.put(in.gravity, 1.0, noise.gravity);
  w.put(in.command[0], kLinVelScale, 0.0);
  w.put(in.command[1], kLinVelScale, 0.0);
  w.put(in.command[2], kAngVelScale, 0.0);
  w.put(in.joint_offset, 1.0, noise.dof_pos);
  w.put(in.joint_vel, kJointVelScale, noise.dof_vel);
  w.put(in.actions, 1.0, 0.0);
  if (field) {
    float scan[kHeightScanPoints];
    height_scan(*field, in, scan);
    for (float h : scan) w.put(h, kHeightScale, noise.height);
  }
  out[w.at++] = static_cast<float>(in.beta);  // never noisy: the operator sets it
}

}  // namespace dppo
