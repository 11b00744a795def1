#include "dppo/tasks/locomotion/deployment.h"

#include <vector>

#include "dppo/tasks/locomotion/lstm_actuator.h"
#include "dppo/tasks/locomotion/observation.h"
#include "dppo/tasks/locomotion/robot.h"

namespace dppo {

namespace {

Json part(const char* name, int size, double scale, const char* meaning) {
  return {{"name", name}, {"size", size}, {"scale", scale}, {"meaning", meaning}};
}

// The observation in column order, as write_observation writes it (observation.cc).
Json observation_layout(bool height_scan) {
  Json parts = Json::array();
  parts.push_back(part("base_lin_vel", 3, kLinVelScale, "base linear velocity, base frame, m/s"));
  parts.push_back(
      part("base_ang_vel", 3, kAngVelScale, "base angular velocity, base frame, rad/s"));
  parts.push_back(part("projected_gravity", 3, 1.0, "unit gravity vector in the base frame"));
  parts.push_back(part("command_lin_vel", 2, kLinVelScale, "commanded vx, vy, base frame, m/s"));
  parts.push_back(part("command_yaw_rate", 1, kAngVelScale, "commanded yaw rate, rad/s"));
  parts.push_back(part("joint_pos", kNumJoints, 1.0, "joint angle - default_joint_pos, rad"));
  parts.push_back(part("joint_vel", kNumJoints, kJointVelScale, "joint velocity, rad/s"));
  parts.push_back(part("last_action", kNumJoints, 1.0, "the previous tick's action"));
  if (height_scan) {
    parts.push_back(part("height_scan", kHeightScanPoints, kHeightScale,
                         "clip(base_z - 0.5 - terrain height, -1, 1) m on a yaw-aligned grid, "
                         "x -0.8..0.8 (17 points), y -0.5..0.5 (11 points), x-major"));
  }
  parts.push_back(part("beta", 1, 1.0, "the risk parameter, the policy's separate input"));
  return parts;
}

Json robot_model(const std::string& robot) {
  if (robot == "anymal_c") {
    return "ANYmal C, ANYbotics' URDF as legged_gym ships it (52.13 kg; "
           "src/dppo/tasks/locomotion/anymal_c.xml from assets/robots/anymal_c/anymal_c.urdf)";
  }
  return "an ANYmal-C-like model written from public facts (47.4 kg; "
         "src/dppo/tasks/locomotion/anymal_c_like.xml)";
}

// The actuator model the policy was trained with: a deployment must reproduce it.
Json actuator_model(const ControlConfig& c) {
  if (c.actuator == "pd") {
    return {{"kind", "pd"},
            {"meaning",
             "torque = kp (target - q) - kd dq, clipped to +-torque_limit, at every "
             "physics step"}};
  }
  Json a = {{"kind", c.actuator}, {"file", c.actuator_network}};
  if (c.actuator == "lstm") {
    if (c.actuator_network.empty()) {
      a["file"] = "anydrive_v3_lstm.pt (legged_gym's ANYdrive v3 network, built in)";
      a["sha256"] = anydrive_v3_sha256();
    }
    a["meaning"] =
        "torque = network(position error = target - q, velocity = dq), one 2-layer LSTM state "
        "per joint, zeroed at reset, at every physics step, clipped to +-torque_limit";
  } else {
    a["meaning"] = "torque = network([12, 6] history of 3 errors and 3 velocities)";
  }
  return a;
}

}  // namespace

Json locomotion_deployment(const LocomotionConfig& config, bool height_scan) {
  static const std::vector<std::string> joints = {"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA",
                                                  "RF_HFE", "RF_KFE", "LH_HAA", "LH_HFE",
                                                  "LH_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};
  const auto& pose = default_joint_angles();
  const auto& c = config.control;
  return {
      {"robot", config.robot},
      {"robot_model", robot_model(config.robot)},
      {"joint_order", joints},
      {"default_joint_pos", std::vector<double>(pose.begin(), pose.end())},
      {"action", "joint position target = default_joint_pos + action_scale * action"},
      {"action_scale", c.action_scale},
      {"actuator", actuator_model(c)},
      {"kp", c.kp},
      {"kd", c.kd},
      {"torque_limit", c.torque_limit},
      {"velocity_limit", c.velocity_limit},  // rad/s where the torque falls to 0; 0: none
      {"control_dt", c.sim_dt * c.decimation},
      {"physics_dt", c.sim_dt},
      {"observation_clip", kClip},
      {"observation", observation_layout(height_scan)},
  };
}

}  // namespace dppo
