// Building the batch: the shared world (terrain, models, reward table) and the env pool.
#include <algorithm>
#include <cmath>

#include "dppo/tasks/locomotion/locomotion_env.h"

namespace dppo {

namespace {

// Copies of the model whose terrain friction and base mass are drawn from the configured ranges
// (legged_gym also buckets friction); envs pick one at reset.
void add_randomized_models(LocomotionWorld& world, uint64_t seed) {
  const auto& dr = world.config.domain_rand;
  Rng rng(mix_seed(seed, 0x6d6f64656cULL));
  for (int k = 0; k < dr.model_buckets; ++k) {
    MjModelPtr copy(mj_copyModel(nullptr, world.models[0].get()));
    copy->geom_friction[3 * world.index.terrain_geom] =
        std::uniform_real_distribution<double>(dr.friction[0], dr.friction[1])(rng);
    copy->body_mass[world.index.base_body] +=
        std::uniform_real_distribution<double>(dr.added_mass[0], dr.added_mass[1])(rng);
    world.models.push_back(std::move(copy));
  }
}

}  // namespace

std::shared_ptr<const LocomotionWorld> make_locomotion_world(const TrainConfig& config,
                                                             const TaskOptions& options,
                                                             bool rough) {
  return make_locomotion_world(
      config, options,
      rough ? std::optional(generate_terrain(config.locomotion.terrain, config.seed))
            : std::nullopt,
      rough);
}

std::shared_ptr<const LocomotionWorld> make_locomotion_world(const TrainConfig& config,
                                                             const TaskOptions& options,
                                                             std::optional<Terrain> terrain,
                                                             bool height_scan) {
  auto world = std::make_shared<LocomotionWorld>();
  world->config = config.locomotion;
  world->options = options;
  world->beta_range = beta_range(config);
  world->terrain = std::move(terrain);
  world->height_scan = height_scan;
  world->models.push_back(
      build_scene(world->field() ? &*world->terrain : nullptr, config.locomotion.control));
  world->index = index_robot(world->models[0].get());
  // evaluation is deterministic unless eval_randomize keeps training's randomisation
  world->randomize = !options.evaluation || config.locomotion.eval_randomize;
  if (world->randomize) add_randomized_models(*world, config.seed);
  const auto& control = config.locomotion.control;
  world->policy_dt = control.sim_dt * control.decimation;
  world->terms = reward_terms(config.locomotion.rewards, world->policy_dt);
  world->max_steps = std::max(
      1, static_cast<int>(std::lround(config.locomotion.episode_length / world->policy_dt)));
  return world;
}

EnvSpec locomotion_spec(const LocomotionWorld& world) {
  EnvSpec spec;
  spec.num_obs = locomotion_num_obs(world.scanned_field() != nullptr);
  spec.num_actions = kNumJoints;
  spec.beta_column = spec.num_obs - 1;
  spec.episode_metrics = {"terrain_level", "lin_vel_error", "ang_vel_error", "base_contact",
                          "unstable"};
  for (const auto& term : world.terms) spec.episode_metrics.push_back("reward/" + term.name);
  return spec;
}

namespace {

std::unique_ptr<VecEnv> make_locomotion(const TrainConfig& config, const TaskOptions& options,
                                        int num_envs, bool rough) {
  auto world = make_locomotion_world(config, options, rough);
  int slot = 0;
  return std::make_unique<EnvPool>(
      locomotion_spec(*world), [&] { return std::make_unique<LocomotionEnv>(world, slot++); },
      num_envs, config.env.num_threads);
}

}  // namespace

std::unique_ptr<VecEnv> make_locomotion_flat(const TrainConfig& config, const TaskOptions& options,
                                             int num_envs) {
  return make_locomotion(config, options, num_envs, false);
}

std::unique_ptr<VecEnv> make_locomotion_rough(const TrainConfig& config, const TaskOptions& options,
                                              int num_envs) {
  return make_locomotion(config, options, num_envs, true);
}

}  // namespace dppo
