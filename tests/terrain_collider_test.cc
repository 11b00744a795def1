// dppo's terrain collider (terrain_collider.h) against geometry and against MuJoCo's own
// functions: a foot sphere on a tilted field touches its plane exactly and as MuJoCo's prisms
// say, a thigh, shank or base geom gets MuJoCo's contacts to the bit, and the key marks every
// model of a batch. What it changes in the robots' motion is measured by bench/physics_bench.cc
// (docs/physics.md), not asserted: a dropped robot's landing is chaotic under either test.
#include "dppo/tasks/locomotion/terrain_collider.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "dppo/config/config_file.h"
#include "dppo/config/task_registry.h"
#include "dppo/tasks/locomotion/locomotion_env.h"

namespace dppo {
namespace {

// A height field turned about z and a free body holding a sphere, a capsule and a box at its
// origin, each tested alone against the field.
constexpr const char* kScene = R"(
<mujoco>
  <size nuser_geom="1"/>
  <asset><hfield name="h" nrow="15" ncol="21" size="1.0 0.7 0.4 0.2"/></asset>
  <worldbody>
    <geom name="field" type="hfield" hfield="h" pos="0.1 -0.2 0.3" euler="0 0 0.3"/>
    <body name="probe">
      <freejoint/>
      <geom name="sphere" type="sphere" size="0.03"/>
      <geom name="capsule" type="capsule" size="0.04 0.1"/>
      <geom name="box" type="box" size="0.2 0.07 0.09"/>
    </body>
  </worldbody>
</mujoco>)";

struct Scene {
  MjModelPtr model = load_model_from_string(kScene, "collider test");
  MjDataPtr data{mj_makeData(model.get())};
  int field = mj_name2id(model.get(), mjOBJ_GEOM, "field");
  int hfield_rows = model->hfield_nrow[0], hfield_cols = model->hfield_ncol[0];

  // heights in [0, 1] of the elevation, from (row, column)
  template <typename Height>
  void shape(Height height) {
    for (int r = 0; r < hfield_rows; ++r) {
      for (int c = 0; c < hfield_cols; ++c) {
        model->hfield_data[r * hfield_cols + c] = static_cast<float>(height(r, c));
      }
    }
  }
  // the probe's origin at `local` in the field's frame, turned by a random rotation
  void place(const mjtNum local[3], std::mt19937& rng) {
    mjtNum world[3];
    mju_rotVecMat(world, local, data->geom_xmat + 9 * field);
    std::normal_distribution<double> normal;
    mjtNum quat[4] = {normal(rng), normal(rng), normal(rng), normal(rng)};
    mju_normalize4(quat);
    for (int k = 0; k < 3; ++k) data->qpos[k] = world[k] + model->geom_pos[3 * field + k];
    for (int k = 0; k < 4; ++k) data->qpos[3 + k] = quat[k];
    mj_kinematics(model.get(), data.get());
  }
  int collide(mjfCollision f, int geom, mjContact* con) {
    return f(model.get(), data.get(), con, field, geom, 0);
  }
  int geom(const char* name) const { return mj_name2id(model.get(), mjOBJ_GEOM, name); }
};

TEST(TerrainCollider, ASphereOnATiltedFieldTouchesItsPlaneExactlyAndAsMuJoCoSays) {
  Scene s;
  // the plane z = 0.4 (0.2 + 0.3 u + 0.2 v), u and v the field's x and y in [0, 1]
  s.shape([&](int r, int c) {
    return 0.2 + 0.3 * c / (s.hfield_cols - 1.0) + 0.2 * r / (s.hfield_rows - 1.0);
  });
  const mjtNum slope_x = 0.4 * 0.3 / 2.0, slope_y = 0.4 * 0.2 / 1.4;
  mjtNum normal[3] = {-slope_x, -slope_y, 1};
  mju_normalize3(normal);
  use_terrain_collider(s.model.get(), s.field, true);
  mj_kinematics(s.model.get(), s.data.get());
  const int sphere = s.geom("sphere");
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> across(-0.8, 0.8), gap(-0.015, 0.01);
  int touching = 0, same_count = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double x = across(rng), y = 0.8 * across(rng);
    const double surface = 0.4 * (0.2 + 0.3 * (x + 1.0) / 2.0 + 0.2 * (y + 0.7) / 1.4);
    const double expected = gap(rng);  // the sphere's distance to the plane
    const mjtNum local[3] = {x + normal[0] * (0.03 + expected), y + normal[1] * (0.03 + expected),
                             surface + normal[2] * (0.03 + expected)};
    s.place(local, rng);
    mjContact ours[mjMAXCONPAIR], theirs[mjMAXCONPAIR];
    const int n = s.collide(mjCOLLISIONFUNC[mjGEOM_HFIELD][mjGEOM_SPHERE], sphere, ours);
    const int m = s.collide(mujoco_terrain_function(mjGEOM_SPHERE), sphere, theirs);
    ASSERT_EQ(n > 0, expected < 0) << "trial " << trial << ", distance " << expected;
    ASSERT_EQ(m > 0, n > 0) << "trial " << trial << ", distance " << expected;
    touching += n > 0;
    mjtNum world_normal[3];
    mju_rotVecMat(world_normal, normal, s.data->geom_xmat + 9 * s.field);
    if (n == 0) continue;
    // the deepest contact is the face under the centre: the plane's distance and normal, at the
    // point between the surfaces; the others are neighbours' edges within reach, shallower
    auto deepest = [](mjContact* con, int count) {
      return *std::min_element(con, con + count,
                               [](const auto& a, const auto& b) { return a.dist < b.dist; });
    };
    const mjContact face = deepest(ours, n);
    EXPECT_NEAR(face.dist, expected, 1e-6);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(face.frame[k], world_normal[k], 1e-6);
      const mjtNum centre = s.data->geom_xpos[3 * sphere + k];
      EXPECT_NEAR(face.pos[k], centre - world_normal[k] * (0.03 + 0.5 * expected), 1e-6);
    }
    // MuJoCo's prisms give as many contacts, the deepest the same to MPR's accuracy (seen: 0.3
    // mm, 6.5 degrees)
    same_count += n == m;
    const mjContact prism = deepest(theirs, m);
    EXPECT_NEAR(prism.dist, expected, 5e-4) << "trial " << trial;
    EXPECT_GT(mju_dot3(prism.frame, world_normal), 0.99) << "trial " << trial;
  }
  EXPECT_GT(touching, 100);
  EXPECT_LT(touching, 250);
  EXPECT_GT(same_count, 0.9 * touching);
}

TEST(TerrainCollider, OtherGeomsGetMuJoCosContactsToTheBit) {
  Scene s;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0, 1);
  s.shape([&](int, int) { return unit(rng); });  // rough: every cell a step
  use_terrain_collider(s.model.get(), s.field, true);
  mj_kinematics(s.model.get(), s.data.get());
  std::uniform_real_distribution<double> across(-1.1, 1.1), height(-0.1, 0.8);
  int skipped = 0, touching = 0;
  for (const char* name : {"capsule", "box"}) {
    const int g = s.geom(name);
    const int type = s.model->geom_type[g];
    for (int trial = 0; trial < 400; ++trial) {
      const mjtNum local[3] = {across(rng), 0.8 * across(rng), height(rng)};
      s.place(local, rng);
      mjContact ours[mjMAXCONPAIR], theirs[mjMAXCONPAIR];
      const int n = s.collide(mjCOLLISIONFUNC[mjGEOM_HFIELD][type], g, ours);
      const int m = s.collide(mujoco_terrain_function(type), g, theirs);
      ASSERT_EQ(n, m) << name << " trial " << trial;
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(ours[i].dist, theirs[i].dist);
        for (int k = 0; k < 3; ++k) EXPECT_EQ(ours[i].pos[k], theirs[i].pos[k]);
        for (int k = 0; k < 3; ++k) EXPECT_EQ(ours[i].frame[k], theirs[i].frame[k]);
      }
      touching += n > 0;
      skipped += n == 0 && local[2] > 0;
    }
  }
  EXPECT_GT(touching, 50);  // both kinds of pose were tried
  EXPECT_GT(skipped, 50);
}

TEST(TerrainCollider, TheKeyMarksEveryModelOfTheBatchAndTheDefaultIsMuJoCos) {
  TrainConfig c;
  c.task = "locomotion_rough";
  c.locomotion.terrain.rows = 2, c.locomotion.terrain.cols = 4;
  validate(c);
  const auto plain = make_locomotion_world(c.locomotion, task_context(c), {}, true);
  EXPECT_FALSE(uses_dppo_collider(plain->models[0].get(), plain->index.terrain_geom));
  apply_override(c, "locomotion.physics.collider=\"dppo\"");
  const auto world = make_locomotion_world(c.locomotion, task_context(c), {}, true);
  ASSERT_GT(world->models.size(), 1u);  // randomised copies of the nominal model
  for (const auto& m : world->models) {
    EXPECT_TRUE(uses_dppo_collider(m.get(), world->index.terrain_geom));
  }
}

}  // namespace
}  // namespace dppo
