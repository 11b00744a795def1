// Terrain of the locomotion task: a grid of tiles, rows = difficulty levels, columns = terrain
// types in configured proportions (legged_gym's layout), stored as one height field that is both
// MuJoCo's collision surface and the source of the height scan.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dppo/tasks/locomotion/locomotion_config.h"

namespace dppo {

// Terrain types; the order is that of TerrainConfig::proportions.
enum class TerrainType {
  kSmoothSlope,
  kRoughSlope,
  kStairsUp,
  kStairsDown,
  kDiscreteObstacles,
  kSteppingStones,
  kGaps,
  kPit,  // legged_gym's pit: the centre platform sunk by 1.0 x difficulty, climbed out of
  kFlat,
  // a wall to climb whichever way the robot walks, of a height drawn per tile from
  // TerrainConfig::tall_step_heights whatever the level: the step-up test's situation in training
  kTallStep,
  kStep,  // a single step of TerrainConfig::step_height (the step-up experiment)
};
constexpr int kNumProportionTypes = 10;  // every type but kStep is chosen by proportion
std::string terrain_type_name(TerrainType type);
TerrainType parse_terrain_type(const std::string& name);  // throws std::invalid_argument

// Heights h[iy][ix] in metres on a regular grid: sample (ix, iy) lies at
// (x0 + ix * resolution, y0 + iy * resolution). Between samples the surface is MuJoCo's: each
// cell is split into two triangles along its (ix, iy)-(ix + 1, iy + 1) diagonal.
struct HeightField {
  int nx = 0, ny = 0;
  double resolution = 0.1;
  double x0 = 0, y0 = 0;
  std::vector<float> heights;  // [ny * nx], row iy holds one y

  float& at(int ix, int iy) { return heights[static_cast<size_t>(iy) * nx + ix]; }
  float at(int ix, int iy) const { return heights[static_cast<size_t>(iy) * nx + ix]; }
  // Height of the surface at (x, y); points outside are clamped to the border.
  double height_at(double x, double y) const;
  float min_height() const;
  float max_height() const;
};

struct Terrain {
  HeightField field;
  int rows = 0, cols = 0;                  // levels x columns
  double tile_length = 8, tile_width = 8;  // m, along x (levels) and y (columns)
  std::vector<TerrainType> column_types;   // [cols]
  // [cols] smooth-slope columns whose pyramid falls toward the centre (legged_gym inverts the
  // first half of them); false elsewhere
  std::vector<bool> column_inverted;
  std::vector<std::array<double, 3>> origins;  // [rows * cols] spawn point of each tile centre

  const std::array<double, 3>& origin(int row, int col) const { return origins[row * cols + col]; }
};

// A deterministic terrain for (config, seed). With config.type set, every column has that type.
Terrain generate_terrain(const TerrainConfig& config, uint64_t seed);

}  // namespace dppo
