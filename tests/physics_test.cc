// locomotion.physics: the keys reach every model of the batch (the nominal one and the
// randomised copies), the defaults are the model file's (the joints' armature too), and a
// pyramidal batch steps without running out of constraint rows.
#include <gtest/gtest.h>

#include "dppo/config/config_file.h"
#include "dppo/config/task_registry.h"
#include "dppo/tasks/locomotion/locomotion_env.h"

namespace dppo {
namespace {

TrainConfig rough(const std::vector<std::string>& overrides) {
  TrainConfig c;
  c.task = "locomotion_rough";
  c.locomotion.terrain.rows = 2, c.locomotion.terrain.cols = 4;
  for (const auto& o : overrides) apply_override(c, o);
  validate(c);
  return c;
}

std::shared_ptr<const LocomotionWorld> rough_world(const std::vector<std::string>& overrides) {
  const TrainConfig c = rough(overrides);
  return make_locomotion_world(c.locomotion, task_context(c), {}, true);
}

TEST(LocomotionPhysics, DefaultsAreTheModelFiles) {
  const auto world = rough_world({});
  const mjModel* m = world->models[0].get();
  EXPECT_EQ(m->opt.cone, mjCONE_ELLIPTIC);
  EXPECT_EQ(m->opt.solver, mjSOL_NEWTON);
  EXPECT_EQ(m->opt.iterations, 20);
  EXPECT_EQ(m->opt.tolerance, 1e-8);
  EXPECT_EQ(m->opt.impratio, 100);
  EXPECT_EQ(m->njmax, 150);
  for (int g = 0; g < m->ngeom; ++g) EXPECT_EQ(m->geom_condim[g], 3) << g;
}

// the armature of the 12 leg joints and of the base's 6 free dofs
std::pair<std::vector<double>, std::vector<double>> armature(const mjModel* m) {
  std::vector<double> legs, base;
  for (int j = 0; j < m->njnt; ++j) {
    const int dofs = m->jnt_type[j] == mjJNT_FREE ? 6 : 1;
    for (int d = 0; d < dofs; ++d) {
      (dofs == 6 ? base : legs).push_back(m->dof_armature[m->jnt_dofadr[j] + d]);
    }
  }
  return {legs, base};
}

TEST(LocomotionPhysics, ArmatureIsTheModelFilesUnlessSet) {
  const std::vector<double> free(6, 0.0);
  const auto urdf = armature(rough_world({})->models[0].get());
  EXPECT_EQ(urdf.first, std::vector<double>(12, 0.0));  // the URDF has none
  EXPECT_EQ(urdf.second, free);
  const auto like = armature(rough_world({"locomotion.robot=\"anymal_c_like\""})->models[0].get());
  EXPECT_EQ(like.first, std::vector<double>(12, 0.01));  // anymal_c_like.xml's default class
  EXPECT_EQ(like.second, free);
  const auto world = rough_world({"locomotion.physics.armature=0.02"});
  ASSERT_GT(world->models.size(), 1u);
  for (const auto& model : world->models) {
    const auto set = armature(model.get());
    EXPECT_EQ(set.first, std::vector<double>(12, 0.02));
    EXPECT_EQ(set.second, free);  // the base is not driven
  }
}

TEST(LocomotionPhysics, KeysReachEveryModelOfTheBatch) {
  const auto world =
      rough_world({"locomotion.physics.cone=\"pyramidal\"", "locomotion.physics.solver=\"pgs\"",
                   "locomotion.physics.iterations=7", "locomotion.physics.tolerance=1e-6",
                   "locomotion.physics.impratio=3", "locomotion.physics.friction=\"feet\""});
  ASSERT_GT(world->models.size(), 1u);  // randomised copies of the nominal model
  for (const auto& model : world->models) {
    const mjModel* m = model.get();
    EXPECT_EQ(m->opt.cone, mjCONE_PYRAMIDAL);
    EXPECT_EQ(m->opt.solver, mjSOL_PGS);
    EXPECT_EQ(m->opt.iterations, 7);
    EXPECT_EQ(m->opt.tolerance, 1e-6);
    EXPECT_EQ(m->opt.impratio, 3);
    EXPECT_GE(m->njmax, 4 * m->nconmax + 24);  // 4 rows per pyramidal contact of condim 3
    for (int g = 0; g < m->ngeom; ++g) {
      EXPECT_EQ(m->geom_condim[g], world->index.kind[g] == GeomKind::kFoot ? 3 : 1) << g;
    }
  }
}

TEST(LocomotionPhysics, APyramidalBatchStepsWithoutDroppingContacts) {
  auto env = make_task(rough({"locomotion.physics.cone=\"pyramidal\""}), {}, 32);
  env->reset(1);
  Rng rng(3);
  std::normal_distribution<float> normal(0.f, 1.f);
  std::vector<float> actions(32 * kNumJoints);
  std::vector<double> overflow;
  for (int s = 0; s < 150; ++s) {
    for (auto& a : actions) a = normal(rng);
    env->step(actions);
    for (float o : env->obs()) ASSERT_TRUE(std::isfinite(o));
    const auto& names = env->spec().episode_metrics;
    const size_t column = std::find(names.begin(), names.end(), "contact_overflow") - names.begin();
    for (const auto& e : env->take_finished_episodes()) overflow.push_back(e.metrics[column]);
  }
  ASSERT_FALSE(overflow.empty());  // random actions make robots fall within 3 s
  for (double o : overflow) EXPECT_EQ(o, 0);
}

// MuJoCo's fatal errors become exceptions with its text: its own handler printed "Press Enter to
// exit ...", blocked on standard input and ignored SIGTERM (a failed allocation under a memory
// limit, say).
TEST(MujocoErrors, AreExceptionsNotAPromptOnStandardInput) {
  route_mujoco_errors();
  try {
    mju_error_i("could not allocate %d bytes", 42);
    FAIL();
  } catch (const MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("could not allocate 42 bytes"), std::string::npos)
        << e.what();
  }
  // and MuJoCo keeps working after one
  const MjModelPtr model = load_model_from_string(
      "<mujoco><worldbody><body><freejoint/><geom size='0.1'/></body></worldbody></mujoco>", "one");
  MjDataPtr data(mj_makeData(model.get()));
  mj_step(model.get(), data.get());
  EXPECT_LT(data->qpos[2], 0);
}

}  // namespace
}  // namespace dppo
