// The quadruped's MuJoCo model from its URDF (ANYbotics' ANYmal C as legged_gym loads it): MuJoCo's
// own URDF import fuses the fixed joints and sums the fused links' masses and inertias; the model
// file dppo simulates (anymal_c.xml) is written from that compiled model, with legged_gym's
// choices: cylinders as capsules, no self collision, the contact classes of its config (feet;
// thigh and shank shapes penalised; base contact ends the episode). tools/urdf_to_mjcf writes the
// file; a test keeps the committed file equal to what this function makes of the URDF.
#pragma once

#include <string>

#include "dppo/env/mujoco_handles.h"

namespace dppo {

// The URDF compiled by MuJoCo as it is, with a floating base (a free joint above `base`), the
// visuals discarded and MuJoCo's inertia balancing on (one fused inertia of the file fails
// MuJoCo's A + B >= C check without it). The reference the generated model is tested against.
MjModelPtr compile_urdf(const std::string& urdf_text);

// dppo's model file for that robot: the same bodies, joints (LF, RF, LH, RH x HAA, HFE, KFE),
// masses, inertias and collision shapes, the cylinders as capsules of the same radius and length,
// plus visual-only links between the joints (no collision, no mass). Throws std::runtime_error
// naming what is missing when the URDF is not a quadruped of that layout.
std::string mjcf_from_urdf(const std::string& urdf_text);

}  // namespace dppo
