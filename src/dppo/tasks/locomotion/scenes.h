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
