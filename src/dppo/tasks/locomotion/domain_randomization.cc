#include "dppo/tasks/locomotion/domain_randomization.h"

#include "dppo/tasks/locomotion/uniform.h"

namespace dppo {

void add_randomized_models(std::vector<MjModelPtr>& models, const RobotIndex& index,
                           const DomainRandConfig& dr, uint64_t seed) {
  Rng rng(mix_seed(seed, 0x6d6f64656cULL));
  for (int k = 0; k < dr.model_buckets; ++k) {
    MjModelPtr copy(mj_copyModel(nullptr, models[0].get()));
    copy->geom_friction[3 * index.terrain_geom] = uniform(rng, dr.friction[0], dr.friction[1]);
    copy->body_mass[index.base_body] += uniform(rng, dr.added_mass[0], dr.added_mass[1]);
    models.push_back(std::move(copy));
  }
}

const mjModel* pick_model(const std::vector<MjModelPtr>& models, Rng& rng) {
  if (models.size() == 1) return models[0].get();
  return models[1 + std::uniform_int_distribution<size_t>(0, models.size() - 2)(rng)].get();
}

void randomize_initial_state(mjData* data, Rng& rng) {
  for (int j = 0; j < kNumJoints; ++j) data->qpos[7 + j] *= uniform(rng, 0.5, 1.5);
  for (int k = 0; k < 6; ++k) data->qvel[k] = uniform(rng, -0.5, 0.5);
}

void push_robot(mjData* data, const DomainRandConfig& dr, Rng& rng) {
  data->qvel[0] = uniform(rng, -dr.push_velocity, dr.push_velocity);
  data->qvel[1] = uniform(rng, -dr.push_velocity, dr.push_velocity);
}

}  // namespace dppo
