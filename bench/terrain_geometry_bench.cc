// Height field or boxes for stairs? The same pyramid stairs tile (stairs_down, a pyramid, at a
// difficulty level) simulated as one MuJoCo height field (what the task uses) and as nested box
// geoms on a plane, with the same robots and the same random joint targets:
//   build/bench/terrain_geometry_bench [--robots 128] [--steps 2000] [--levels 2,5,9]
//                                      [--noise 0.1] [--spread 3.3] [--tiles 1]
// --tiles N builds N box tiles (a full terrain has ~80 stairs tiles) to include the cost of
// many static geoms in MuJoCo's broad phase.
// Robots drop from 0.6 m at points within +-spread m of the tile centre (1.2: all on the centre
// platform, standing; 3.3: over the steps, where most stumble and lie on them) and follow random
// joint targets (+-noise rad around the default pose, new every 0.1 s) under PD.
// Prints mj_step/s on one thread, MuJoCo's collision share and contacts per step for each.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench_clock.h"
#include "dppo/tasks/locomotion/robot.h"

namespace dppo {
namespace {

using bench::Clock;
using bench::clock_us;
using bench::seconds;

// terrain.cc's stairs: ring k (k = 0 outermost) of width `width` at height k * step, up to the
// platform; as boxes: box k covers rings >= k, from the ground to k * step.
std::string stairs_boxes(double cx, double cy, double half, double width, double step, int top) {
  std::ostringstream xml;
  for (int k = 1; k <= top; ++k) {
    const double h = half - k * width;
    xml << "<geom type=\"box\" pos=\"" << cx << " " << cy << " " << 0.5 * k * step << "\" size=\""
        << h << " " << h << " " << 0.5 * k * step
        << "\" contype=\"1\" conaffinity=\"0\" friction=\"1 0.005 0.0001\"/>\n";
  }
  return xml.str();
}

struct Result {
  double steps_per_s = 0, collision_share = 0, contacts = 0;
  double upright = 0;  // share of robots whose base ends over 0.35 m above the start's ground
};

Result run(const mjModel* m, const std::vector<std::array<double, 3>>& starts, int steps,
           double noise_rad) {
  std::vector<MjDataPtr> data;
  for (const auto& s : starts) {
    data.emplace_back(mj_makeData(m));
    mjData* d = data.back().get();
    d->qpos[0] = s[0], d->qpos[1] = s[1], d->qpos[2] = s[2] + 0.6;
    for (int j = 0; j < kNumJoints; ++j) d->qpos[7 + j] = default_joint_angles()[j];
  }
  mjcb_time = clock_us;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-noise_rad, noise_rad);
  std::vector<double> targets(kNumJoints * starts.size());
  double contacts = 0;
  const auto start = Clock::now();
  for (int s = 0; s < steps; ++s) {
    if (s % 20 == 0) {  // new random targets around the default pose every 0.1 s
      for (size_t k = 0; k < targets.size(); ++k) {
        targets[k] = default_joint_angles()[k % kNumJoints] + noise(rng);
      }
    }
    for (size_t r = 0; r < data.size(); ++r) {
      mjData* d = data[r].get();
      for (int j = 0; j < kNumJoints; ++j) {
        d->ctrl[j] = 80.0 * (targets[r * kNumJoints + j] - d->qpos[7 + j]) - 2.0 * d->qvel[6 + j];
      }
      mj_step(m, d);
      contacts += d->ncon;
    }
  }
  const double wall = seconds(start);
  Result result;
  result.steps_per_s = steps * data.size() / wall;
  double step_us = 0, collision_us = 0;
  for (const auto& d : data) {
    step_us += d->timer[mjTIMER_STEP].duration;
    collision_us += d->timer[mjTIMER_POS_COLLISION].duration;
  }
  result.collision_share = collision_us / step_us;
  result.contacts = contacts / (static_cast<double>(steps) * data.size());
  for (size_t r = 0; r < data.size(); ++r) {
    result.upright += (data[r]->qpos[2] - starts[r][2] > 0.35) / static_cast<double>(data.size());
  }
  mjcb_time = nullptr;
  return result;
}

std::vector<int> parse_list(const char* text) {
  std::vector<int> values;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) values.push_back(std::stoi(item));
  return values;
}

}  // namespace
}  // namespace dppo

int main(int argc, char** argv) {
  using namespace dppo;
  int robots = 128, steps = 2000;
  double noise = 0.1, spread = 3.3;
  int tiles = 1;
  std::vector<int> levels = {2, 5, 9};
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--robots")
      robots = std::stoi(argv[i + 1]);
    else if (flag == "--steps")
      steps = std::stoi(argv[i + 1]);
    else if (flag == "--levels")
      levels = parse_list(argv[i + 1]);
    else if (flag == "--noise")
      noise = std::stod(argv[i + 1]);
    else if (flag == "--spread")
      spread = std::stod(argv[i + 1]);
    else if (flag == "--tiles")
      tiles = std::stoi(argv[i + 1]);
    else
      return std::fprintf(stderr, "unknown option %s\n", flag.c_str()), 2;
  }
  TerrainConfig config;
  config.type = "stairs_down";
  config.cols = 1;
  const LocomotionConfig robot;  // the default robot and its control
  std::printf(
      "stairs_down, %d robots within +-%.1f m x %d sim steps, joint targets +-%.2f rad, "
      "%d box tiles, 1 thread\n",
      robots, spread, steps, noise, tiles);
  std::printf(
      "level | step m | height field: steps/s collision contacts upright | boxes: "
      "steps/s collision contacts upright | boxes / hfield\n");
  const Terrain terrain = generate_terrain(config, 1);
  const MjModelPtr hfield = build_scene(&terrain, robot);
  for (int level : levels) {
    const auto& o = terrain.origin(level, 0);
    const double d = static_cast<double>(level) / config.rows;
    const double step =
        std::round((0.05 + 0.18 * d) / config.vertical_scale) * config.vertical_scale;
    const double half = 0.5 * config.tile_length;
    const int top = static_cast<int>((half - 0.5 * config.platform_size) / 0.31);
    std::string xml = robot_xml(robot.robot);
    const auto floor = xml.find("<geom name=\"floor\"");
    const auto end = xml.find("/>", floor) + 2;
    std::string geoms;
    for (int t = 0; t < tiles; ++t) {  // tile 0 under the robots, the others beside it along y
      geoms += stairs_boxes(o[0], o[1] + t * config.tile_width, half, 0.31, step, top);
    }
    xml.insert(end, "\n" + geoms);
    const MjModelPtr boxes = load_model_from_string(xml, "stairs_boxes");
    // the same start points on the tile, over all rings
    std::mt19937 rng(level);
    std::uniform_real_distribution<double> offset(-spread, spread);
    std::vector<std::array<double, 3>> starts;
    for (int r = 0; r < robots; ++r) {
      const double x = o[0] + offset(rng), y = o[1] + offset(rng);
      starts.push_back({x, y, terrain.field.height_at(x, y)});
    }
    const Result a = run(hfield.get(), starts, steps, noise);
    const Result b = run(boxes.get(), starts, steps, noise);
    std::printf("%5d | %6.3f | %8.0f %6.0f%% %6.1f %5.0f%% | %8.0f %6.0f%% %6.1f %5.0f%% | x%.2f\n",
                level, step, a.steps_per_s, 100 * a.collision_share, a.contacts, 100 * a.upright,
                b.steps_per_s, 100 * b.collision_share, b.contacts, 100 * b.upright,
                b.steps_per_s / a.steps_per_s);
  }
  return 0;
}
