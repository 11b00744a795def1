// Building the batch: the shared world (terrain, models, reward table) and the env pool.
#include <algorithm>
#include <cmath>

#include "dppo/tasks/locomotion/domain_randomization.h"
#include "dppo/tasks/locomotion/locomotion_env.h"
#include "dppo/util/memory.h"

namespace dppo {

std::shared_ptr<const LocomotionWorld> make_locomotion_world(const LocomotionConfig& config,
                                                             const TaskContext& context,
                                                             const TaskOptions& options,
                                                             bool rough) {
  return make_locomotion_world(
      config, context, options,
      rough ? std::optional(generate_terrain(config.terrain, context.seed)) : std::nullopt, rough);
}

std::shared_ptr<const LocomotionWorld> make_locomotion_world(const LocomotionConfig& config,
                                                             const TaskContext& context,
                                                             const TaskOptions& options,
                                                             std::optional<Terrain> terrain,
                                                             bool height_scan) {
  auto world = std::make_shared<LocomotionWorld>();
  world->config = config;
  world->options = options;
  world->beta_range = context.beta_range;
  world->terrain = std::move(terrain);
  world->height_scan = height_scan;
  world->models.push_back(build_scene(world->field() ? &*world->terrain : nullptr, config));
  world->index = index_robot(world->models[0].get());
  apply_physics(world->models[0].get(), world->index, config.physics);
  // evaluation is deterministic unless eval_randomize keeps training's randomisation
  world->randomize = !options.evaluation || config.eval_randomize;
  if (world->randomize) {
    add_randomized_models(world->models, world->index, config.domain_rand, context.seed);
  }
  world->policy_dt = config.control.sim_dt * config.control.decimation;
  world->terms = reward_terms(config.rewards, world->policy_dt);
  world->max_steps =
      std::max(1, static_cast<int>(std::lround(config.episode_length / world->policy_dt)));
  return world;
}

EnvSpec locomotion_spec(const LocomotionWorld& world) {
  EnvSpec spec;
  spec.num_obs = locomotion_num_obs(world.scanned_field() != nullptr);
  spec.num_actions = kNumJoints;
  spec.beta_column = spec.num_obs - 1;
  spec.episode_metrics = {"terrain_level",    "lin_vel_error",    "ang_vel_error",
                          "base_contact",     "unstable",         "contact_overflow",
                          "collision_points", "collision_bodies", "original_return"};
  spec.return_metric = "original_return";  // PPO1 / PPO2 are scored on the original reward
  for (const auto& term : world.terms) spec.episode_metrics.push_back("reward/" + term.name);
  spec.report_columns = {{"lin_vel_error", "lin_vel_error"}};  // falls: early terminations
  spec.action_bound = spec.obs_bound = 100.0;                  // legged_gym's clips
  spec.max_episode_steps = world.max_steps;
  return spec;
}

namespace {

std::unique_ptr<VecEnv> make_locomotion(const LocomotionConfig& config, const TaskContext& context,
                                        const TaskOptions& options, int num_envs, bool rough) {
  auto world = make_locomotion_world(config, context, options, rough);
  // what a robot keeps resident, measured (RSS of 2048 robots against 256 on rough terrain:
  // 0.45 MiB each); its mjData reserves ~7 MB, most of which (contact and constraint space) is
  // never touched, so the reservation would refuse batches that fit
  constexpr int64_t kResidentBytesPerRobot = 512 << 10;
  check_memory("num_envs (robots)", num_envs, kResidentBytesPerRobot);
  int slot = 0;
  return std::make_unique<EnvPool>(
      locomotion_spec(*world), [&] { return std::make_unique<LocomotionEnv>(world, slot++); },
      num_envs, context.num_threads);
}

}  // namespace

std::unique_ptr<VecEnv> make_locomotion_flat(const LocomotionConfig& config,
                                             const TaskContext& context, const TaskOptions& options,
                                             int num_envs) {
  return make_locomotion(config, context, options, num_envs, false);
}

std::unique_ptr<VecEnv> make_locomotion_rough(const LocomotionConfig& config,
                                              const TaskContext& context,
                                              const TaskOptions& options, int num_envs) {
  return make_locomotion(config, context, options, num_envs, true);
}

}  // namespace dppo
