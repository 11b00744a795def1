#include "dppo/tasks/locomotion/terrain.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace dppo {

namespace {

using Rng64 = std::mt19937_64;

const char* const kTypeNames[] = {"smooth_slope", "rough_slope",     "stairs_up", "stairs_down",
                                  "discrete",     "stepping_stones", "gaps",      "pit",
                                  "flat",         "tall_step",       "step"};

// One tile being drawn: heights at samples (i, j), positions relative to the tile centre.
struct Tile {
  int n = 0, m = 0;  // samples along x and y
  double res = 0.1;
  std::vector<float> h;

  float& at(int i, int j) { return h[static_cast<size_t>(j) * n + i]; }
  double u(int i) const { return i * res - 0.5 * n * res; }  // x from the centre
  double v(int j) const { return j * res - 0.5 * m * res; }  // y from the centre
  // distance from the centre in the max norm: the pyramids' rings
  double ring(int i, int j) const { return std::max(std::abs(u(i)), std::abs(v(j))); }
  double half() const { return 0.5 * std::min(n, m) * res; }

  template <typename F>
  void for_each(F&& f) {
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < n; ++i) f(i, j);
  }
  void flatten_platform(double size, float height) {
    for_each([&](int i, int j) {
      if (ring(i, j) < 0.5 * size) at(i, j) = height;
    });
  }
};

// a pyramid rising (slope > 0) or falling toward the flat centre platform
void slope(Tile& t, double slope, double platform) {
  t.for_each([&](int i, int j) {
    t.at(i, j) = static_cast<float>(slope * (t.half() - std::max(t.ring(i, j), 0.5 * platform)));
  });
}

// uniform noise on a 0.2 m grid, bilinearly interpolated (legged_gym's random uniform terrain)
void add_noise(Tile& t, double amplitude, double step, Rng64& rng) {
  const int coarse = 2;
  const int cn = t.n / coarse + 2, cm = t.m / coarse + 2;
  std::uniform_int_distribution<int> level(static_cast<int>(-amplitude / step),
                                           static_cast<int>(amplitude / step));
  std::vector<double> grid(static_cast<size_t>(cn) * cm);
  for (auto& g : grid) g = level(rng) * step;
  t.for_each([&](int i, int j) {
    const double x = static_cast<double>(i) / coarse, y = static_cast<double>(j) / coarse;
    const int a = static_cast<int>(x), b = static_cast<int>(y);
    const double fx = x - a, fy = y - b;
    auto g = [&](int p, int q) { return grid[static_cast<size_t>(q) * cn + p]; };
    const double value = (1 - fx) * (1 - fy) * g(a, b) + fx * (1 - fy) * g(a + 1, b) +
                         (1 - fx) * fy * g(a, b + 1) + fx * fy * g(a + 1, b + 1);
    t.at(i, j) += static_cast<float>(value);
  });
}

// rings of steps toward the centre platform, each step_height higher (lower if negative); a
// robot leaving the centre climbs stairs with step_height < 0 (legged_gym's "stairs up")
void stairs(Tile& t, double step_width, double step_height, double platform) {
  const int top = static_cast<int>((t.half() - 0.5 * platform) / step_width);
  t.for_each([&](int i, int j) {
    const int k = std::min(static_cast<int>((t.half() - t.ring(i, j)) / step_width), top);
    t.at(i, j) = static_cast<float>(step_height * k);
  });
}

// random boxes of 1-2 m and heights +-height, +-height / 2 around a flat centre platform
void discrete_obstacles(Tile& t, double height, double platform, Rng64& rng) {
  std::uniform_real_distribution<double> size(1.0, 2.0), unit(0.0, 1.0);
  const double heights[] = {-height, -0.5 * height, 0.5 * height, height};
  for (int k = 0; k < 20; ++k) {
    const double w = size(rng), l = size(rng);
    const double cx = (unit(rng) - 0.5) * t.n * t.res, cy = (unit(rng) - 0.5) * t.m * t.res;
    const float hk = static_cast<float>(heights[static_cast<int>(unit(rng) * 4) % 4]);
    t.for_each([&](int i, int j) {
      if (std::abs(t.u(i) - cx) < 0.5 * w && std::abs(t.v(j) - cy) < 0.5 * l) t.at(i, j) = hk;
    });
  }
  t.flatten_platform(platform, 0.0f);
}

// square stones of `stone` m with `gap` m between them over a pit of `depth`
void stepping_stones(Tile& t, double stone, double gap, double depth, double platform) {
  const double pitch = stone + gap;
  t.for_each([&](int i, int j) {
    const double x = std::fmod(t.u(i) + t.half(), pitch), y = std::fmod(t.v(j) + t.half(), pitch);
    t.at(i, j) = (x < stone && y < stone) ? 0.0f : static_cast<float>(depth);
  });
  t.flatten_platform(platform, 0.0f);
}

// a ring-shaped gap of width `gap` around the centre platform
void gaps(Tile& t, double gap, double depth, double platform) {
  t.for_each([&](int i, int j) {
    const double r = t.ring(i, j);
    if (r >= 0.5 * platform && r < 0.5 * platform + gap) t.at(i, j) = static_cast<float>(depth);
  });
}

// the centre square of side `platform` sunk by `depth`: one wall to climb whichever way it walks
void pit(Tile& t, double depth, double platform) {
  t.flatten_platform(platform, static_cast<float>(-depth));
}

// flat, then one step up of `height` from 1 m ahead (+x) of the centre on
void single_step(Tile& t, double height) {
  t.for_each([&](int i, int j) {
    if (t.u(i) >= 1.0) t.at(i, j) = static_cast<float>(height);
  });
}

// The tile of a type at a difficulty in [0, 1], following legged_gym's terrain parameters.
void draw_tile(Tile& t, TerrainType type, bool inverted, double difficulty, const TerrainConfig& c,
               Rng64& rng) {
  const double d = difficulty;
  const double step_height = 0.05 + 0.18 * d;
  switch (type) {
    case TerrainType::kSmoothSlope:
      return slope(t, (inverted ? -0.4 : 0.4) * d, c.platform_size);
    case TerrainType::kRoughSlope:
      slope(t, 0.4 * d, c.platform_size);
      return add_noise(t, 0.05, c.vertical_scale, rng);
    case TerrainType::kStairsUp:
      return stairs(t, 0.31, -step_height, c.platform_size);
    case TerrainType::kStairsDown:
      return stairs(t, 0.31, step_height, c.platform_size);
    case TerrainType::kDiscreteObstacles:
      return discrete_obstacles(t, 0.05 + 0.2 * d, c.platform_size, rng);
    case TerrainType::kSteppingStones:
      return stepping_stones(t, 1.5 * (1.05 - d), d == 0 ? 0.05 : 0.1, -1.0, c.platform_size + 1);
    case TerrainType::kGaps:
      return gaps(t, 1.0 * d, -1.0, c.platform_size);
    case TerrainType::kPit:
      return pit(t, 1.0 * d, c.platform_size + 1);
    case TerrainType::kFlat:
      return;
    case TerrainType::kTallStep: {
      // the pit's shape (a 4 m platform, 2 m of run-up from the centre), not its depth: the
      // height is independent of the level, so every robot meets tall steps, not only those the
      // distance curriculum has promoted
      std::uniform_real_distribution<double> height(c.tall_step_heights[0], c.tall_step_heights[1]);
      return pit(t, height(rng), c.platform_size + 1);
    }
    case TerrainType::kStep:
      return single_step(t, c.step_height);
  }
}

// legged_gym's column assignment: column j takes the type whose cumulative proportion covers j /
// cols; smooth slopes in the first half of their share are inverted
std::pair<TerrainType, bool> column_type(const TerrainConfig& c, int col) {
  if (!c.type.empty()) return {parse_terrain_type(c.type), false};
  double total = 0;
  for (double p : c.proportions) total += p;
  const double choice = (col + 0.001) / c.cols * total;
  double cumulative = 0;
  for (int k = 0; k < static_cast<int>(c.proportions.size()); ++k) {
    cumulative += c.proportions[k];
    if (choice < cumulative)
      return {static_cast<TerrainType>(k), k == 0 && choice < 0.5 * cumulative};
  }
  return {TerrainType::kFlat, false};
}

}  // namespace

std::string terrain_type_name(TerrainType type) { return kTypeNames[static_cast<int>(type)]; }

TerrainType parse_terrain_type(const std::string& name) {
  std::string known;
  for (int k = 0; k <= static_cast<int>(TerrainType::kStep); ++k) {
    if (name == kTypeNames[k]) return static_cast<TerrainType>(k);
    known += (k ? ", " : "") + std::string(kTypeNames[k]);
  }
  throw std::invalid_argument("unknown terrain type '" + name + "' (known: " + known + ")");
}

double HeightField::height_at(double x, double y) const {
  const double fx = std::clamp((x - x0) / resolution, 0.0, nx - 1.0);
  const double fy = std::clamp((y - y0) / resolution, 0.0, ny - 1.0);
  const int ix = std::min(static_cast<int>(fx), nx - 2),
            iy = std::min(static_cast<int>(fy), ny - 2);
  const double a = fx - ix, b = fy - iy;
  const double h00 = at(ix, iy), h11 = at(ix + 1, iy + 1);
  // MuJoCo's triangles: split along the (ix, iy)-(ix + 1, iy + 1) diagonal
  if (a >= b) return h00 + a * (at(ix + 1, iy) - h00) + b * (h11 - at(ix + 1, iy));
  return h00 + b * (at(ix, iy + 1) - h00) + a * (h11 - at(ix, iy + 1));
}

float HeightField::min_height() const { return *std::min_element(heights.begin(), heights.end()); }
float HeightField::max_height() const { return *std::max_element(heights.begin(), heights.end()); }

Terrain generate_terrain(const TerrainConfig& c, uint64_t seed) {
  Terrain terrain;
  terrain.rows = c.rows, terrain.cols = c.cols;
  terrain.tile_length = c.tile_length, terrain.tile_width = c.tile_width;
  const double res = c.horizontal_scale;
  const int tn = static_cast<int>(std::lround(c.tile_length / res));
  const int tm = static_cast<int>(std::lround(c.tile_width / res));
  const int border = static_cast<int>(std::lround(c.border / res));

  HeightField& f = terrain.field;
  f.resolution = res;
  f.nx = 2 * border + c.rows * tn + 1, f.ny = 2 * border + c.cols * tm + 1;
  f.x0 = -border * res, f.y0 = -border * res;  // tile (0, 0) starts at the world origin
  f.heights.assign(static_cast<size_t>(f.nx) * f.ny, 0.0f);

  Rng64 rng(seed);
  for (int col = 0; col < c.cols; ++col) {
    const auto [type, inverted] = column_type(c, col);
    terrain.column_types.push_back(type);
    terrain.column_inverted.push_back(inverted);
  }
  terrain.origins.resize(static_cast<size_t>(c.rows) * c.cols);
  for (int row = 0; row < c.rows; ++row) {
    for (int col = 0; col < c.cols; ++col) {
      Tile tile{tn, tm, res, std::vector<float>(static_cast<size_t>(tn) * tm, 0.0f)};
      draw_tile(tile, terrain.column_types[col], terrain.column_inverted[col],
                static_cast<double>(row) / c.rows, c, rng);
      float centre = -1e9f;
      for (int j = 0; j < tm; ++j) {
        for (int i = 0; i < tn; ++i) {
          const float h =
              static_cast<float>(std::round(tile.at(i, j) / c.vertical_scale) * c.vertical_scale);
          f.at(border + row * tn + i, border + col * tm + j) = h;
          if (std::abs(tile.u(i)) < 0.5 && std::abs(tile.v(j)) < 0.5) centre = std::max(centre, h);
        }
      }
      terrain.origins[row * c.cols + col] = {(row + 0.5) * c.tile_length,
                                             (col + 0.5) * c.tile_width, centre};
    }
  }
  return terrain;
}

}  // namespace dppo
