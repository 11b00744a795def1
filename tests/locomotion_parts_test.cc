// The parts of the quadruped task on their own: the terrain against MuJoCo and legged_gym, the
// observation layout, the actuator models.
#include <gtest/gtest.h>
#include <torch/script.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>

#include "dppo/config/config_file.h"
#include "dppo/config/task_registry.h"
#include "dppo/tasks/locomotion/contacts.h"
#include "dppo/tasks/locomotion/locomotion_env.h"
#include "support/small_terrain.h"

namespace dppo {
namespace {

TEST(Terrain, HeightsMatchMuJoCosCollisionSurface) {
  const Terrain terrain = generate_terrain(small_terrain(), 3);
  const MjModelPtr model = build_scene(&terrain, LocomotionConfig{});
  MjDataPtr data(mj_makeData(model.get()));
  mj_forward(model.get(), data.get());
  const int floor = mj_name2id(model.get(), mjOBJ_GEOM, "floor");
  const HeightField& f = terrain.field;
  Rng rng(7);
  std::uniform_real_distribution<double> x(f.x0 + 0.2, f.x0 + (f.nx - 1) * f.resolution - 0.2);
  std::uniform_real_distribution<double> y(f.y0 + 0.2, f.y0 + (f.ny - 1) * f.resolution - 0.2);
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    const mjtNum origin[3] = {x(rng), y(rng), 10.0}, down[3] = {0, 0, -1};
    const mjtNum distance = mj_rayHfield(model.get(), data.get(), floor, origin, down);
    ASSERT_GE(distance, 0);
    worst = std::max(worst, std::abs((10.0 - distance) - f.height_at(origin[0], origin[1])));
  }
  EXPECT_LT(worst, 2e-4) << "height field and MuJoCo disagree";
}

TEST(Terrain, DefaultMixHasThePapersSevenTypesAndInvertedSlopes) {
  TerrainConfig c;  // 10 levels x 20 columns
  const Terrain t = generate_terrain(c, 1);
  std::set<TerrainType> types(t.column_types.begin(), t.column_types.end());
  EXPECT_EQ(types.size(), 7u);
  EXPECT_FALSE(types.count(TerrainType::kFlat));
  EXPECT_FALSE(types.count(TerrainType::kSteppingStones));
  EXPECT_TRUE(types.count(TerrainType::kPit));
  // the smooth slopes: the first rises toward its centre, the second falls toward it
  std::vector<int> smooth;
  for (int col = 0; col < t.cols; ++col) {
    if (t.column_types[col] == TerrainType::kSmoothSlope) smooth.push_back(col);
  }
  ASSERT_EQ(smooth.size(), 2u);
  const int top = t.rows - 1;
  auto centre_minus_edge = [&](int col) {
    const auto& o = t.origin(top, col);
    return o[2] - t.field.height_at(o[0] - 3.9, o[1]);
  };
  EXPECT_TRUE(t.column_inverted[smooth[0]]);
  EXPECT_LT(centre_minus_edge(smooth[0]), -0.5);  // 0.4 x 0.9 x 2.5 m = 0.9 m down at level 9
  EXPECT_FALSE(t.column_inverted[smooth[1]]);
  EXPECT_GT(centre_minus_edge(smooth[1]), 0.5);
}

TEST(Terrain, IsDeterministicAndFollowsLeggedGymsParameters) {
  const TerrainConfig c = small_terrain();
  const Terrain a = generate_terrain(c, 3);
  EXPECT_EQ(a.field.heights, generate_terrain(c, 3).field.heights);
  EXPECT_NE(a.field.heights, generate_terrain(c, 4).field.heights);
  ASSERT_EQ(a.column_types.size(), 8u);
  EXPECT_EQ(a.column_types[2], TerrainType::kStairsUp);
  EXPECT_EQ(a.column_types[7], TerrainType::kPit);
  // stairs up on level 2 of 3 (legged_gym's sign): leaving the centre, steps of
  // 0.05 + 0.18 * 2/3 = 0.17 m every 0.31 m lead up to the tile's edge
  const auto& o = a.origin(2, 2);
  const double outer = a.field.height_at(o[0] - 3.9, o[1]);
  const double next = a.field.height_at(o[0] - 3.9 + 0.31 + 0.05, o[1]);
  EXPECT_NEAR(outer - next, 0.17, 0.005 + 1e-6);
  EXPECT_NEAR(o[2], a.field.height_at(o[0], o[1]), 1e-6);  // spawn on the platform
  EXPECT_LT(o[2], -1.0);
  const auto& down = a.origin(2, 3);  // stairs down: the centre is the top
  EXPECT_GT(down[2], 1.0);
  // a pit of level 2 of 3: a 4 m platform 0.667 m deep, the wall 2 m from the centre
  const auto& pit = a.origin(2, 7);
  EXPECT_NEAR(pit[2], -0.665, 0.005);
  EXPECT_NEAR(a.field.height_at(pit[0] + 1.9, pit[1]), pit[2], 1e-6);
  EXPECT_NEAR(a.field.height_at(pit[0] + 2.1, pit[1]), 0.0, 1e-6);
  // a gap tile of the hardest level has a 1 m deep ring around its platform
  const auto& g = a.origin(2, 6);
  EXPECT_NEAR(a.field.height_at(g[0] + 1.5 + 0.3, g[1]), -1.0, 1e-6);
  EXPECT_THROW(parse_terrain_type("lava"), std::invalid_argument);
}

TEST(Terrain, TallStepWallsAreDrawnPerTileWhateverTheLevel) {
  TerrainConfig c = small_terrain();
  c.rows = 6;
  c.proportions = {0, 0, 0, 0, 0, 0, 0, 0, 0, 1};  // every column tall steps
  const Terrain t = generate_terrain(c, 5);
  std::vector<double> walls;
  for (int row = 0; row < t.rows; ++row) {
    for (int col = 0; col < t.cols; ++col) {
      ASSERT_EQ(t.column_types[col], TerrainType::kTallStep);
      const auto& o = t.origin(row, col);
      // the pit's shape: a 4 m platform, the wall 2 m from the centre on every side
      EXPECT_NEAR(t.field.height_at(o[0] - 1.9, o[1]), o[2], 1e-6);
      EXPECT_NEAR(t.field.height_at(o[0], o[1] + 2.1), 0.0, 1e-6);
      walls.push_back(-o[2]);
    }
  }
  for (double h : walls) {
    EXPECT_GE(h, 0.15 - 0.005);
    EXPECT_LE(h, 0.60 + 0.005);
  }
  // independent of the level: the lowest level holds tall walls as well as low ones
  const auto first_row_end = walls.begin() + t.cols;
  EXPECT_GT(*std::max_element(walls.begin(), first_row_end) -
                *std::min_element(walls.begin(), first_row_end),
            0.1);
  // without the tenth share nothing of a terrain changes (its draws happen on its tiles only)
  TerrainConfig eight = small_terrain(), ten = small_terrain();
  ten.proportions.push_back(0.0);
  ten.proportions.push_back(0.0);
  EXPECT_EQ(generate_terrain(eight, 3).field.heights, generate_terrain(ten, 3).field.heights);
}

TEST(Observation, LayoutScalesAndHeightScan) {
  HeightField f;
  f.nx = f.ny = 41, f.resolution = 0.1, f.x0 = f.y0 = -2.0;
  f.heights.resize(41 * 41);
  for (int iy = 0; iy < 41; ++iy)
    for (int ix = 0; ix < 41; ++ix) f.at(ix, iy) = static_cast<float>(0.1 * (f.x0 + 0.1 * ix));
  ObservationInput in;
  in.lin_vel = {1, 0, 0};
  in.command = {0.5, 0, 1};
  in.base_position = {0, 0, 0.6};
  in.beta = -0.7;
  std::vector<float> obs(locomotion_num_obs(true));
  ASSERT_EQ(obs.size(), 236u);
  write_observation(in, &f, NoiseConfig{}, nullptr, obs);
  EXPECT_FLOAT_EQ(obs[0], 2.0f);    // lin vel x 2
  EXPECT_FLOAT_EQ(obs[9], 1.0f);    // command vx x 2
  EXPECT_FLOAT_EQ(obs[11], 0.25f);  // yaw rate x 0.25
  EXPECT_FLOAT_EQ(obs.back(), -0.7f);
  // the ground rises 0.1 m per m along x: the first scan point (-0.8, -0.5) is 0.08 m low
  EXPECT_NEAR(obs[48], 5 * (0.6 - 0.5 + 0.08), 1e-5);
  // yawed by 90 degrees the scan's x axis points along world y, where the ground is level
  in.yaw = std::numbers::pi / 2;
  write_observation(in, &f, NoiseConfig{}, nullptr, obs);
  EXPECT_NEAR(obs[48], 5 * (0.6 - 0.5 - 0.1 * 0.5), 1e-5);
  EXPECT_EQ(locomotion_num_obs(false), 49);
}

TEST(Actuator, NetworkActuatorReproducesPd) {
  // a TorchScript actuator that computes PD from the newest history entries
  torch::jit::Module module("pd_net");
  module.define(R"(
    def forward(self, x):
        return 80.0 * x[:, 0] - 2.0 * x[:, 3]
  )");
  const auto path = std::filesystem::temp_directory_path() / "dppo_pd_actuator.pt";
  module.save(path.string());
  ControlConfig control;
  control.actuator = "network";
  control.actuator_network = path.string();
  auto network = make_actuator(control);
  PdActuator pd(80.0, 2.0);
  double e[kNumJoints], v[kNumJoints], a[kNumJoints], b[kNumJoints];
  for (int j = 0; j < kNumJoints; ++j) e[j] = 0.1 * j - 0.4, v[j] = 0.3 - 0.05 * j;
  network->torques(e, v, a);
  pd.torques(e, v, b);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_NEAR(a[j], b[j], 1e-4);
  control.actuator_network = "/nonexistent/actuator.pt";
  try {
    make_actuator(control);
    FAIL();
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("control.actuator_network"), std::string::npos);
  }
}

TEST(Actuator, MotorTorqueFollowsTheTorqueSpeedLineWhenDriving) {
  ControlConfig control;                                 // 80 N m
  EXPECT_DOUBLE_EQ(motor_torque(100, 15, control), 80);  // no velocity limit: only the clip
  EXPECT_DOUBLE_EQ(motor_torque(-30, 15, control), -30);
  control.velocity_limit = 20;
  EXPECT_DOUBLE_EQ(motor_torque(100, 5, control), 60);      // 80 * (1 - 5 / 20)
  EXPECT_DOUBLE_EQ(motor_torque(-100, -10, control), -40);  // symmetric
  EXPECT_DOUBLE_EQ(motor_torque(30, 10, control), 30);      // under the line: unchanged
  EXPECT_DOUBLE_EQ(motor_torque(100, 25, control), 0);      // past the no-load speed
  EXPECT_DOUBLE_EQ(motor_torque(-100, 10, control), -80);   // braking: the full limit
  EXPECT_DOUBLE_EQ(motor_torque(100, 0, control), 80);
}

// Runs a robot that keeps its default pose (action 0) in evaluation mode.

}  // namespace
}  // namespace dppo
