// What a robot integrator needs besides the network to run a locomotion policy: the joint order,
// the default pose, how an action becomes a joint target and torque, the control rate and the
// observation's layout and scales. Written into every export's metadata (docs/deploying.md).
#pragma once

#include "dppo/tasks/locomotion/locomotion_config.h"
#include "dppo/util/json.h"

namespace dppo {

Json locomotion_deployment(const LocomotionConfig& config, bool height_scan);

}  // namespace dppo
