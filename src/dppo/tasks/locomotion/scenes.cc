#include "dppo/tasks/locomotion/scenes.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dppo/util/parse_number.h"

namespace dppo {

namespace {

double parse_number(const std::string& text, const std::string& spec) {
  if (const auto value = parse_finite_number(text)) return *value;
  throw std::invalid_argument("scene '" + spec + "': '" + text + "' is not a number");
}

// The course's height profile along x (m); the barrier spans |y| < 2 m only, so that a robot
// can walk around it as the paper's risk-averse policy does (route d).
double course_height(double x, double y) {
  using L = CourseLayout;
  if (x < L::kStairsStart) return L::kPlatformHeight;  // start platform
  if (x < L::kStairsEnd) {
    return L::kPlatformHeight -
           L::kStairRise * (std::floor((x - L::kStairsStart) / L::kStairRun) + 1);
  }
  if (x >= L::kBarrierStart && x < L::kBarrierEnd) {
    return std::abs(y) < L::kBarrierHalfWidth ? L::kBarrierHeight : 0.0;
  }
  if (x < L::kRampStart) return 0.0;
  if (x < L::kRampEnd) {  // 12 degrees
    return L::kRampHeight * (x - L::kRampStart) / (L::kRampEnd - L::kRampStart);
  }
  if (x < L::kPitStart) return L::kRampHeight;  // platform
  if (x < L::kPitEnd) return 0.0;               // the pit
  return L::kRampHeight;                        // its far wall
}

Terrain obstacle_course(double resolution) {
  Terrain t;
  HeightField& f = t.field;
  f.resolution = resolution;
  f.x0 = -3.0, f.y0 = -5.0;
  f.nx = static_cast<int>(std::lround(28.0 / resolution)) + 1;
  f.ny = static_cast<int>(std::lround(10.0 / resolution)) + 1;
  f.heights.resize(static_cast<size_t>(f.nx) * f.ny);
  for (int iy = 0; iy < f.ny; ++iy) {
    for (int ix = 0; ix < f.nx; ++ix) {
      f.at(ix, iy) =
          static_cast<float>(course_height(f.x0 + ix * resolution + 1e-9, f.y0 + iy * resolution));
    }
  }
  t.rows = t.cols = 1;
  t.tile_length = 28.0, t.tile_width = 10.0;
  t.column_types = {TerrainType::kFlat};
  t.column_inverted = {false};
  t.origins = {{CourseLayout::kStartX, 0.0, CourseLayout::kPlatformHeight}};
  return t;
}

PlayScene tile_scene(const std::string& spec, TerrainConfig config, const std::string& type,
                     int level, uint64_t seed) {
  config.type = type;
  config.cols = 1;
  if (level < 0 || level >= config.rows) {
    throw std::invalid_argument("scene '" + spec + "': level must be in 0.." +
                                std::to_string(config.rows - 1));
  }
  PlayScene scene{spec, generate_terrain(config, seed), {}};
  const auto& origin = scene.terrain->origin(level, 0);
  scene.start = {origin[0], origin[1], 0.0};
  return scene;
}

}  // namespace

std::string scene_help() {
  std::string types;
  for (int k = 0; k < kNumProportionTypes; ++k) {
    types += (k ? ", " : "") + terrain_type_name(static_cast<TerrainType>(k));
  }
  return "flat | course | step[:HEIGHT_M] | TYPE[:LEVEL] with TYPE one of " + types;
}

PlayScene make_play_scene(const std::string& spec, const TerrainConfig& config, uint64_t seed) {
  const auto colon = spec.find(':');
  const std::string name = spec.substr(0, colon);
  const std::string arg = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if (colon != std::string::npos && arg.empty()) {
    throw std::invalid_argument("scene '" + spec + "': expected a value after ':' (" +
                                scene_help() + ")");
  }
  if (name == "flat" && arg.empty()) return {spec, std::nullopt, {0, 0, 0}};
  if (name == "course" && arg.empty())
    return {spec, obstacle_course(config.horizontal_scale), {CourseLayout::kStartX, 0, 0}};
  if (name == "step") {
    TerrainConfig step = config;
    step.rows = 1;
    if (!arg.empty()) step.step_height = parse_number(arg, spec);
    if (std::abs(step.step_height) > 2.0) {
      throw std::invalid_argument("scene '" + spec + "': step height must be within +-2 m");
    }
    return tile_scene(spec, step, "step", 0, seed);
  }
  TerrainType type;
  try {
    type = parse_terrain_type(name);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("unknown scene '" + spec + "': expected " + scene_help());
  }
  const double level = arg.empty() ? std::min(5, config.rows - 1) : parse_number(arg, spec);
  if (level != std::floor(level)) {
    throw std::invalid_argument("scene '" + spec + "': the level must be a whole number");
  }
  return tile_scene(spec, config, terrain_type_name(type), static_cast<int>(level), seed);
}

std::vector<SpawnPose> side_by_side(const SpawnPose& start, int robots, double spacing) {
  std::vector<SpawnPose> poses;
  for (int r = 0; r < robots; ++r) {
    SpawnPose pose = start;
    pose.y += spacing * (r - 0.5 * (robots - 1));
    poses.push_back(pose);
  }
  return poses;
}

}  // namespace dppo
