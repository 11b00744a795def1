// Scenes of the viewer and the recorder: flat ground, one terrain type at a difficulty level, the
// step-up experiment's single step, and an obstacle course like the paper's Figure 6.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dppo/tasks/locomotion/locomotion_config.h"
#include "dppo/tasks/locomotion/locomotion_env.h"
#include "dppo/tasks/locomotion/terrain.h"

namespace dppo {

struct PlayScene {
  std::string name;
  std::optional<Terrain> terrain;  // none: a flat plane
  SpawnPose start;                 // of the middle robot, facing +x
};

// The obstacle course's sections along +x (m), shared by its height field and the routes of its
// measured protocol (eval/quadruped/obstacle_course.h).
struct CourseLayout {
  static constexpr double kStartX = 1.5;  // the scene's start, on the start platform
  static constexpr double kPlatformHeight = 0.75, kStairsStart = 3.0, kStairsEnd = 4.5;
  static constexpr double kStairRise = 0.25, kStairRun = 0.5;
  static constexpr double kBarrierStart = 8.0, kBarrierEnd = 8.4, kBarrierHeight = 0.55;
  static constexpr double kBarrierHalfWidth = 2.0;  // m in |y|: a robot can walk around it
  static constexpr double kRampStart = 11.0, kRampEnd = 15.0, kRampHeight = 0.85;
  static constexpr double kPitStart = 17.0, kPitEnd = 22.0;  // the pit is kRampHeight deep
};

// Scene names:
//   flat                 a plane
//   TYPE[:LEVEL]         a column of terrain TYPE (stairs_up, gaps, ...; see terrain.h) over all
//                        levels, starting on level LEVEL (0 .. rows - 1, default 5)
//   step[:HEIGHT]        a single step HEIGHT m high (default 0.27) 1 m ahead of the start
//   course               25 cm stairs down, a 55 cm barrier (with a way around it), a ramp up
//                        and an 85 cm drop into a pit, along +x
// Throws std::invalid_argument naming the accepted scenes for anything else.
PlayScene make_play_scene(const std::string& spec, const TerrainConfig& config, uint64_t seed);
std::string scene_help();

// Start poses of `robots` robots side by side (along y, `spacing` m apart) around `start`.
std::vector<SpawnPose> side_by_side(const SpawnPose& start, int robots, double spacing);

}  // namespace dppo
