// The quadruped and its scene: the robot's model file (locomotion.robot: anymal_c.xml, written from
// ANYbotics' URDF by tools/urdf_to_mjcf, or anymal_c_like.xml, written from public facts before
// the URDF was at hand; both compiled into the library) placed on the task's terrain, and the
// indices of the parts the task reads.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dppo/env/mujoco_handles.h"
#include "dppo/tasks/locomotion/locomotion_config.h"
#include "dppo/tasks/locomotion/terrain.h"

namespace dppo {

constexpr int kNumJoints = 12;  // LF, RF, LH, RH x (HAA, HFE, KFE)
constexpr int kNumFeet = 4;

// legged_gym's ANYmal C default pose: HAA 0, HFE +-0.4, KFE -+0.8 (front / hind).
const std::array<double, kNumJoints>& default_joint_angles();
// The MJCF text of a robot (locomotion.robot: anymal_c | anymal_c_like, the files of the same
// names in src/dppo/tasks/locomotion/); throws std::invalid_argument for another name.
const std::string& robot_xml(const std::string& robot);

// config.robot on `terrain` (a height field), or on a flat plane where terrain is null.
MjModelPtr build_scene(const Terrain* terrain, const LocomotionConfig& config);

// The same scene as a MuJoCo XML file for MuJoCo's own tools (`simulate`), with the base 0.6 m
// above the ground at base = (x, y, ground height, yaw) and a keyframe "start" there in the
// default pose; the height field's data in `hfield_file` (a path relative to the XML), written
// as hfield_file_bytes: MuJoCo's binary height-field format (int32 rows, int32 columns, float32
// heights in [0, 1] of the elevation, row-major from -y).
std::string export_scene_xml(const Terrain* terrain, const LocomotionConfig& config,
                             const std::array<double, 4>& base, const std::string& hfield_file);
std::string hfield_file_bytes(const HeightField& field);

// What each geom is, for reading contacts.
enum class GeomKind : int8_t { kOther, kTerrain, kFoot, kPenalized, kBase };
struct RobotIndex {
  int base_body = -1;
  int terrain_geom = -1;
  std::vector<GeomKind> kind;   // [ngeom]
  std::vector<int8_t> foot_of;  // [ngeom] foot index 0..3 of a foot geom, else -1
  std::vector<int> penalized;   // geom ids of thighs and shanks
};
RobotIndex index_robot(const mjModel* model);

// Sets MuJoCo's solver and contact options of `model` (built by build_scene) to `physics`.
void apply_physics(mjModel* model, const RobotIndex& index, const PhysicsConfig& physics);

}  // namespace dppo
