// legged_gym's domain randomisation: model copies with random terrain friction and base mass
// (envs pick one at every reset), random initial joints and base velocities, and pushes.
#pragma once

#include <vector>

#include "dppo/env/mujoco_handles.h"
#include "dppo/env/vec_env.h"
#include "dppo/tasks/locomotion/locomotion_config.h"
#include "dppo/tasks/locomotion/robot.h"

namespace dppo {

// dr.model_buckets copies of models[0] with friction and added mass drawn from their ranges
// (seeded by `seed`), appended to `models`.
void add_randomized_models(std::vector<MjModelPtr>& models, const RobotIndex& index,
                           const DomainRandConfig& dr, uint64_t seed);
// models[0] alone is the nominal model; with copies, a uniformly drawn copy.
const mjModel* pick_model(const std::vector<MjModelPtr>& models, Rng& rng);
// Initial joints scaled by U(0.5, 1.5) each and base velocities U(-0.5, 0.5) (qpos / qvel of a
// freshly reset robot whose joints stand in the default pose).
void randomize_initial_state(mjData* data, Rng& rng);
// A push every push_interval: a uniform xy base velocity of at most push_velocity.
void push_robot(mjData* data, const DomainRandConfig& dr, Rng& rng);

}  // namespace dppo
