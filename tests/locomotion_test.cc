// The quadruped env: standing, resets, spawns, curricula, episode metrics, contacts and rewards.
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

struct Stand {
  int steps = 0;
  bool terminated = false;
  double height = 0;
};
Stand stand(const std::string& task, int steps, const std::string& robot = "anymal_c") {
  TrainConfig config;
  config.task = task;
  config.locomotion.robot = robot;
  if (robot == "anymal_c_like") config.locomotion.control.actuator = "pd";
  config.locomotion.terrain = small_terrain();
  TaskOptions options{true, 0.5};
  auto world = make_locomotion_world(config.locomotion, task_context(config), options,
                                     task == "locomotion_rough");
  LocomotionEnv env(world, 0);
  Rng rng(1);
  env.reset(rng);
  const float zero[kNumJoints] = {};
  Stand s;
  for (; s.steps < steps && !s.terminated; ++s.steps) s.terminated = env.step(zero, rng).terminated;
  s.height = env.data()->qpos[2];
  EXPECT_DOUBLE_EQ(env.beta(), 0.5);
  return s;
}

TEST(LocomotionEnv, DefaultPoseStandsOnFlatGroundAndOnATilePlatform) {
  // the URDF's robot on its actuator network, and the old model on PD motors
  for (const std::string robot : {"anymal_c", "anymal_c_like"}) {
    for (const std::string task : {"locomotion_flat", "locomotion_rough"}) {
      const Stand s = stand(task, 150, robot);  // 3 s
      EXPECT_FALSE(s.terminated) << task << " " << robot;
      EXPECT_EQ(s.steps, 150);
      if (task == "locomotion_flat") {
        // feet 0.519 m (URDF) / 0.567 m below the base at the default pose, 3 cm spheres
        EXPECT_GT(s.height, 0.5) << task << " " << robot;
        EXPECT_LT(s.height, robot == "anymal_c" ? 0.56 : 0.61) << task << " " << robot;
      }
    }
  }
}

// legged_gym's reset (joints x U(0.5, 1.5), base velocities U(-0.5, 0.5)) holds in evaluation
// too: evaluation robots on flat ground start apart, and the same seed gives the same start.
TEST(LocomotionEnv, EvaluationRobotsStartFromLeggedGymsResetState) {
  TrainConfig config;
  config.task = "locomotion_flat";
  auto world = make_locomotion_world(config.locomotion, task_context(config), {true, 0.0}, false);
  const auto start = [&](uint64_t seed) {
    LocomotionEnv env(world, 0);
    Rng rng(seed);
    env.reset(rng);
    const mjData* d = env.data();
    std::vector<double> state(d->qpos + 7, d->qpos + 7 + kNumJoints);
    state.insert(state.end(), d->qvel, d->qvel + 6);
    return state;
  };
  const auto a = start(1), b = start(2);
  EXPECT_EQ(a, start(1));
  EXPECT_NE(a, b);
  const auto& pose = default_joint_angles();
  for (int j = 0; j < kNumJoints; ++j) {
    if (pose[j] == 0) continue;
    const double scale = a[j] / pose[j];
    EXPECT_GE(scale, 0.5);
    EXPECT_LE(scale, 1.5);
  }
  for (int k = 0; k < 6; ++k) EXPECT_LE(std::abs(a[kNumJoints + k]), 0.5);
}

TEST(LocomotionEnv, EvaluationSpawnsAtEveryTileCentreOnce) {
  TrainConfig config;
  config.locomotion.terrain = small_terrain();
  config.locomotion.eval_robots_per_tile = 2;
  auto world = make_locomotion_world(config.locomotion, task_context(config), {true, 0.0}, true);
  const Terrain& t = *world->terrain;
  std::set<std::pair<int, int>> tiles;
  Rng rng(3);
  for (int slot = 0; slot < 2 * t.rows * t.cols; ++slot) {
    LocomotionEnv env(world, slot);
    env.reset(rng);
    const double* q = env.data()->qpos;
    const int row = static_cast<int>(q[0] / t.tile_length),
              col = static_cast<int>(q[1] / t.tile_width);
    EXPECT_NEAR(q[0], t.origin(row, col)[0], 1e-9);  // at the centre
    EXPECT_NEAR(q[1], t.origin(row, col)[1], 1e-9);
    EXPECT_EQ(env.terrain_level(), row);
    tiles.insert({row, col});
    if (slot == 2) {
      EXPECT_EQ(tiles.size(), 2u);  // two robots per tile
    }
  }
  EXPECT_EQ(tiles.size(), static_cast<size_t>(t.rows * t.cols));
  // the first tiles mix levels and types
  EXPECT_TRUE(tiles.count({1, 1}));
}

TEST(LocomotionEnv, TerrainCurriculumMovesByDistanceWalked) {
  TrainConfig config;
  config.locomotion.terrain = small_terrain();  // 3 levels
  auto world = make_locomotion_world(config.locomotion, task_context(config), {}, true);
  const Terrain& t = *world->terrain;
  LocomotionEnv env(world, 0);  // column 0, starts on level 0
  Rng rng(5);
  env.reset(rng);
  ASSERT_EQ(env.terrain_level(), 0);
  // up after more than half a tile (4 m), down after less than half the commanded distance
  auto walk_and_reset = [&](double distance, double speed = 1.0) {
    const auto& origin = t.origin(env.terrain_level(), 0);
    env.set_command(speed, 0.0, 0.0);
    env.data()->qpos[0] = origin[0] + distance;
    env.data()->qpos[1] = origin[1];
    env.reset(rng);
    return env.terrain_level();
  };
  EXPECT_EQ(walk_and_reset(4.5), 1);
  EXPECT_EQ(walk_and_reset(3.9), 0);  // less than half of 1 m/s x 20 s
  EXPECT_EQ(walk_and_reset(0.0), 0);  // not below the easiest level
  EXPECT_EQ(walk_and_reset(6.0), 1);
  EXPECT_EQ(walk_and_reset(3.5, 0.3), 1);  // more than half of 0.3 m/s x 20 s: stays
  EXPECT_EQ(walk_and_reset(6.0), 2);
  const int after_top = walk_and_reset(6.0);  // past the hardest level: a random level
  EXPECT_GE(after_top, 0);
  EXPECT_LT(after_top, t.rows);
}

TEST(LocomotionEnv, TerrainLevelsSurviveAResume) {
  TrainConfig config;
  config.task = "locomotion_rough";
  config.locomotion.terrain = small_terrain();
  auto first = make_task(config, {}, 6);
  first->reset(1);
  std::vector<int64_t> levels = first->curriculum_state();
  ASSERT_EQ(levels.size(), 6u);
  levels = {2, 1, 0, 2, 2, 1};  // as if the curriculum had moved them
  auto resumed = make_task(config, {}, 6);
  resumed->restore_curriculum_state(levels);
  resumed->reset(2);
  EXPECT_EQ(resumed->curriculum_state(), levels);
  auto& pool = dynamic_cast<EnvPool&>(*resumed);
  const Terrain& t =
      *make_locomotion_world(config.locomotion, task_context(config), {}, true)->terrain;
  for (int i = 0; i < 6; ++i) {  // and they spawn there (within 1 m of the tile centre)
    const double x = dynamic_cast<const LocomotionEnv&>(pool.env(i)).data()->qpos[0];
    EXPECT_NEAR(x, t.origin(static_cast<int>(levels[i]), i % t.cols)[0], 1.0 + 1e-9);
  }
  EXPECT_THROW(resumed->restore_curriculum_state(std::vector<int64_t>{1, 2}),
               std::invalid_argument);
}

TEST(LocomotionEnv, PenaltyCurriculumScalesTorqueAndMotionPenalties) {
  TrainConfig config;
  auto world = make_locomotion_world(config.locomotion, task_context(config), {true, 0.0}, false);
  const EnvSpec spec = locomotion_spec(*world);
  auto sums = [&](int64_t trained) {
    LocomotionEnv env(world, 0);
    env.set_trained_steps(trained);
    Rng rng(1);
    env.reset(rng);
    float action[kNumJoints];
    for (int k = 0; k < 20; ++k) {
      for (int j = 0; j < kNumJoints; ++j) action[j] = 0.3f * std::sin(0.5f * k + j);
      env.step(action, rng);
    }
    std::vector<double> out(spec.episode_metrics.size());
    env.episode_metrics(out.data());
    return out;
  };
  const auto fresh = sums(0), trained = sums(config.locomotion.rewards.penalty_steps);
  for (size_t m = 0; m < fresh.size(); ++m) {
    const std::string& name = spec.episode_metrics[m];
    if (name == "reward/torques" || name == "reward/dof_acc" || name == "reward/action_rate") {
      EXPECT_NEAR(fresh[m], config.locomotion.rewards.penalty_start * trained[m],
                  5e-3 * std::abs(trained[m]))  // the factor grows a little over the 20 steps
          << name;
      EXPECT_NE(trained[m], 0.0) << name;
    } else if (name == "reward/alive") {
      EXPECT_DOUBLE_EQ(fresh[m], trained[m]);
    }
  }
}

TEST(LocomotionEnv, SpecsAndEpisodeMetrics) {
  TrainConfig config;
  config.locomotion.terrain = small_terrain();
  auto world = make_locomotion_world(config.locomotion, task_context(config), {}, true);
  const EnvSpec spec = locomotion_spec(*world);
  EXPECT_EQ(spec.num_obs, 236);
  EXPECT_EQ(spec.num_actions, 12);
  EXPECT_EQ(spec.beta_column, 235);
  EXPECT_EQ(spec.episode_metrics[0], "terrain_level");
  EXPECT_EQ(spec.episode_metrics.back(), "reward/alive");
  EXPECT_EQ(world->max_steps, 1000);     // 20 s at 50 Hz
  EXPECT_EQ(world->models.size(), 17u);  // nominal + 16 randomised
}

// The rough world of small_terrain() for evaluation with a contact buffer of nconmax: below the
// four contacts its feet make, the robot sinks and falls.
std::shared_ptr<const LocomotionWorld> world_with_contacts(TrainConfig config, int nconmax) {
  config.task = "locomotion_rough";
  config.locomotion.terrain = small_terrain();
  config.locomotion.physics.max_contacts = nconmax;  // below the key's range: the test's own
  return make_locomotion_world(config.locomotion, task_context(config), {true, 0.0}, true);
}

// The column of an episode metric, by name.
long metric_column(const LocomotionWorld& world, const std::string& name) {
  const auto metrics = locomotion_spec(world).episode_metrics;
  const long column = std::find(metrics.begin(), metrics.end(), name) - metrics.begin();
  EXPECT_LT(column, static_cast<long>(metrics.size())) << name;
  return column;
}

// The share of steps whose physics dropped contacts (the model's nconmax / njmax were full) is an
// episode metric: none for a robot standing on the terrain; every step from touch-down on once the
// contact buffer holds fewer contacts than its four feet make.
TEST(LocomotionEnv, ContactOverflowIsCountedPerStep) {
  const auto overflow = [&](int nconmax) {
    const auto world = world_with_contacts(TrainConfig{}, nconmax);
    EXPECT_EQ(world->models[0]->nconmax, nconmax);  // the key reached MuJoCo
    const auto spec = locomotion_spec(*world);
    const long column = metric_column(*world, "contact_overflow");
    LocomotionEnv env(world, 0);
    Rng rng(1);
    env.reset(rng);
    const float zero[kNumJoints] = {};
    bool fell = false;  // with too few contacts the robot sinks: an overflow at every step
    for (int step = 0; step < 50 && !fell; ++step) fell = env.step(zero, rng).terminated;
    EXPECT_EQ(fell, nconmax < 4);
    std::vector<double> metrics(spec.episode_metrics.size());
    env.episode_metrics(metrics.data());
    return metrics.at(column);
  };
  EXPECT_EQ(overflow(40), 0.0);  // the model files'
  // every step after the one that touches down: the URDF's robot spawns 5 cm above its feet'
  // reach and sinks in 19 steps, the last 13 with an overflow
  EXPECT_GT(overflow(2), 0.6);
}

// rewards.termination is paid once, at a fall and not at a timeout, and is not part of the
// original reward evaluations score: a robot made to sink (too few contacts) and one that stands
// until its episode ends, each beside a twin without the penalty.
TEST(LocomotionEnv, TerminationRewardIsPaidAtAFallOnly) {
  struct Episode {
    std::vector<double> rewards;
    bool fell = false;
    double original_return = 0;
  };
  const auto run = [](int nconmax, double termination) {
    TrainConfig config;
    config.locomotion.episode_length = 0.4;  // 20 policy steps
    config.locomotion.rewards.termination = termination;
    const auto world = world_with_contacts(config, nconmax);
    LocomotionEnv env(world, 0);
    Rng rng(1);
    env.reset(rng);
    const float zero[kNumJoints] = {};
    Episode episode;
    for (bool done = false; !done;) {
      const auto result = env.step(zero, rng);
      episode.rewards.push_back(result.reward);
      episode.fell = result.terminated;
      done = result.terminated || result.timed_out;
    }
    std::vector<double> metrics(locomotion_spec(*world).episode_metrics.size());
    env.episode_metrics(metrics.data());
    episode.original_return = metrics.at(metric_column(*world, "original_return"));
    return episode;
  };
  const Episode sinks = run(2, -5.0), sinks_plain = run(2, 0.0);
  ASSERT_TRUE(sinks.fell);
  ASSERT_EQ(sinks.rewards.size(), sinks_plain.rewards.size());
  const size_t fall = sinks.rewards.size() - 1;  // the step it fell at
  for (size_t k = 0; k < fall; ++k) EXPECT_FLOAT_EQ(sinks.rewards[k], sinks_plain.rewards[k]) << k;
  EXPECT_NEAR(sinks.rewards[fall] - sinks_plain.rewards[fall], -5.0, 1e-5);
  EXPECT_DOUBLE_EQ(sinks.original_return, sinks_plain.original_return);
  const Episode stands = run(40, -5.0), stands_plain = run(40, 0.0);
  EXPECT_FALSE(stands.fell);
  EXPECT_EQ(stands.rewards.size(), 20u);  // to the timeout
  EXPECT_EQ(stands.rewards, stands_plain.rewards);
  EXPECT_DOUBLE_EQ(stands.original_return, stands_plain.original_return);
}

// Collisions cost per contact point; legged_gym counts bodies. With the robot pushed into the
// terrain, the tracker's counts match a recount from MuJoCo's contact list, and a capsule lying
// across the height field's triangles touches it at several points.
TEST(LocomotionEnv, CollisionsAreCountedPerPointAndPerBody) {
  TrainConfig config;
  config.task = "locomotion_rough";
  config.locomotion.terrain = small_terrain();
  auto world = make_locomotion_world(config.locomotion, task_context(config), {true, 0.0}, true);
  LocomotionEnv env(world, 0);
  Rng rng(1);
  env.reset(rng);
  const mjModel* m = env.model();
  mjData* d = env.data();
  d->qpos[2] -= 0.4;  // the base 0.2 m above the ground: legs into it
  mj_forward(m, d);
  RewardState state;
  ContactTracker().read(m, d, world->index, config.locomotion.rewards, world->policy_dt, state);
  int points = 0;
  std::set<int> bodies;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int geom = world->index.kind[c.geom1] == GeomKind::kTerrain ? c.geom2 : c.geom1;
    mjtNum force[6];
    mj_contactForce(m, d, i, force);
    if (world->index.kind[geom] == GeomKind::kPenalized &&
        std::hypot(force[0], force[1], force[2]) > 0.1) {
      ++points;
      bodies.insert(m->geom_bodyid[geom]);
    }
  }
  EXPECT_EQ(state.collision_points, points);
  EXPECT_EQ(state.collision_bodies, static_cast<int>(bodies.size()));
  EXPECT_GT(points, static_cast<int>(bodies.size()));
  EXPECT_GE(state.collision_cost, points);  // each point costs at least 1
}

TEST(LocomotionConfig, BadValuesNameTheKey) {
  TrainConfig config;
  EXPECT_THROW(apply_override(config, "locomotion.terrain.type=lava"), ConfigError);
  apply_override(config, "locomotion.terrain.proportions=[1, 2]");
  try {
    validate(config);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("locomotion.terrain.proportions"), std::string::npos);
  }
  config = TrainConfig{};
  apply_override(config, "locomotion.commands.lin_vel_x=[1, -1]");
  EXPECT_THROW(validate(config), ConfigError);
}

}  // namespace
}  // namespace dppo
