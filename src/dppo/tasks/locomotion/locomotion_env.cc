// The env's step in order: actuation and physics, the command's heading, reward state (base,
// contacts), reward terms under the penalty curriculum, schedules (commands, pushes), episode end
// and observation. Each noun of the task lives in its own file: commands, contacts, curriculum,
// domain_randomization, rewards, observation.
#include "dppo/tasks/locomotion/locomotion_env.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dppo/tasks/locomotion/curriculum.h"
#include "dppo/tasks/locomotion/domain_randomization.h"
#include "dppo/tasks/locomotion/uniform.h"

namespace dppo {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double yaw_of(const mjtNum* q) {  // quaternion w, x, y, z
  return std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
}

}  // namespace

LocomotionEnv::LocomotionEnv(std::shared_ptr<const LocomotionWorld> world, int slot)
    : world_(std::move(world)),
      config_(world_->config),
      slot_(slot),
      model_(world_->models[0].get()),
      data_(mj_makeData(model_)),
      actuator_(make_actuator(config_.control)),
      obs_(locomotion_num_obs(world_->scanned_field() != nullptr)),
      term_sums_(world_->terms.size()),
      term_values_(world_->terms.size()) {
  if (world_->terrain) {
    // training robots start spread evenly over the columns and the levels 0..max_init_level
    const Terrain& t = *world_->terrain;
    column_ = slot % t.cols;
    level_ = (slot / t.cols) % (std::min(config_.terrain.max_init_level, t.rows - 1) + 1);
  }
}

void LocomotionEnv::restore_curriculum_state(std::span<const int64_t> state) {
  const int rows = world_->terrain ? world_->terrain->rows : 1;
  if (state.size() != 1 || state[0] < 0 || state[0] >= rows) {
    throw std::invalid_argument("locomotion: saved terrain level does not fit the terrain");
  }
  level_ = static_cast<int>(state[0]);
}

void LocomotionEnv::reset(Rng& rng) {
  if (started_) update_curriculum(rng);
  started_ = true;
  model_ = pick_model(world_->models, rng);
  spawn(rng);
  resample_command(rng);
  actuator_->reset();
  steps_ = 0;
  actions_ = last_actions_ = torques_ = {};
  contacts_.reset();
  base_contact_ = unstable_ = false;
  overflow_steps_ = 0;
  collision_points_ = collision_bodies_ = 0;
  lin_vel_error_sum_ = ang_vel_error_sum_ = original_return_ = 0;
  std::fill(term_sums_.begin(), term_sums_.end(), 0.0);
  for (int j = 0; j < kNumJoints; ++j) last_dof_vel_[j] = data_->qvel[6 + j];
  observe_now(rng);
}

void LocomotionEnv::observe_now(Rng& rng) {
  write_observation(observation_input(), world_->scanned_field(), config_.noise,
                    world_->randomize ? &rng : nullptr, obs_);
}

// Places the robot: evaluation robots stand at tile centres with a uniform yaw, training robots
// anywhere within 1 m. Every robot gets legged_gym's reset state (joints scaled by U(0.5, 1.5),
// base velocities U(-0.5, 0.5)): legged_gym's reset does this in play too, so evaluation robots
// start from different states (the paper's confidence intervals are over seeds and spawns; on
// flat ground without it every evaluation robot walked the same trajectory).
void LocomotionEnv::spawn(Rng& rng) {
  const bool eval = world_->options.evaluation;
  mj_resetData(model_, data_.get());
  if (world_->terrain) {
    const Terrain& t = *world_->terrain;
    if (eval) {
      const int tile = (slot_ / std::max(1, config_.eval_robots_per_tile)) % (t.rows * t.cols);
      // a diagonal walk over the grid: any prefix of tiles mixes levels and terrain types
      level_ = tile % t.rows;
      column_ = (tile / t.rows + level_) % t.cols;
    }
    origin_ = t.origin(level_, column_);
  }
  double offset = eval ? 0.0 : 1.0;
  double yaw = uniform(rng, -std::numbers::pi, std::numbers::pi);
  if (spawn_pose_) {
    const HeightField* field = world_->field();
    origin_ = {spawn_pose_->x, spawn_pose_->y,
               field ? field->height_at(spawn_pose_->x, spawn_pose_->y) : 0.0};
    offset = 0, yaw = spawn_pose_->yaw;
  }
  mjtNum* q = data_->qpos;
  q[0] = origin_[0] + uniform(rng, -offset, offset);
  q[1] = origin_[1] + uniform(rng, -offset, offset);
  q[2] = origin_[2] + 0.6;
  q[3] = std::cos(0.5 * yaw), q[4] = 0, q[5] = 0, q[6] = std::sin(0.5 * yaw);
  const auto& pose = default_joint_angles();
  for (int j = 0; j < kNumJoints; ++j) q[7 + j] = pose[j];
  randomize_initial_state(data_.get(), rng);
  mj_forward(model_, data_.get());
}

void LocomotionEnv::resample_command(Rng& rng) {
  command_.resample(config_.commands, world_->beta_range,
                    fixed_beta_ ? fixed_beta_ : world_->options.beta, world_->options.evaluation,
                    rng);
}

bool LocomotionEnv::fix_beta(std::optional<double> beta) {
  fixed_beta_ = beta;
  if (beta) {
    command_.beta = *beta;
    if (!obs_.empty()) obs_.back() = static_cast<float>(*beta);  // the beta column is last
  }
  return true;
}

void LocomotionEnv::update_curriculum(Rng& rng) {
  if (!world_->terrain || world_->options.evaluation || !config_.terrain.curriculum) return;
  const double walked = std::hypot(data_->qpos[0] - origin_[0], data_->qpos[1] - origin_[1]);
  const double commanded = std::hypot(command_.velocity[0], command_.velocity[1]);
  level_ = next_terrain_level(level_, world_->terrain->rows, walked, commanded,
                              world_->terrain->tile_length, config_.episode_length, rng);
}

void LocomotionEnv::simulate(const float* action) {
  const auto& control = config_.control;
  const auto& pose = default_joint_angles();
  last_actions_ = actions_;
  for (int j = 0; j < kNumJoints; ++j) {
    const double a = std::isfinite(action[j]) ? action[j] : 0.0;
    actions_[j] = std::clamp(a, -100.0, 100.0);
  }
  double error[kNumJoints], velocity[kNumJoints], tau[kNumJoints];
  const int bad_before = data_->warning[mjWARN_BADQACC].number;
  const int full_before = buffer_full_warnings();
  for (int k = 0; k < control.decimation; ++k) {
    for (int j = 0; j < kNumJoints; ++j) {
      error[j] = pose[j] + control.action_scale * actions_[j] - data_->qpos[7 + j];
      velocity[j] = data_->qvel[6 + j];
    }
    actuator_->torques(error, velocity, tau);
    for (int j = 0; j < kNumJoints; ++j) {
      torques_[j] = motor_torque(tau[j], velocity[j], control);
      data_->ctrl[j] = torques_[j];
    }
    mj_step(model_, data_.get());
  }
  // contacts or constraints that did not fit nconmax / njmax (anymal_c.xml) were dropped
  overflow_steps_ += buffer_full_warnings() > full_before;
  // MuJoCo resets the data on a bad acceleration; either way the episode is unusable
  unstable_ = data_->warning[mjWARN_BADQACC].number != bad_before;
  for (int k = 0; k < model_->nv && !unstable_; ++k) {
    unstable_ = !std::isfinite(data_->qvel[k]) || std::abs(data_->qvel[k]) > 1e3;
  }
}

int LocomotionEnv::buffer_full_warnings() const {
  return data_->warning[mjWARN_CONTACTFULL].number + data_->warning[mjWARN_CNSTRFULL].number;
}

void LocomotionEnv::fill_base_state(RewardState& state) const {
  const mjData* d = data_.get();
  mjtNum rotation[9], world_gravity[3] = {0, 0, -1}, v[3];
  mju_quat2Mat(rotation, d->qpos + 3);
  mju_mulMatTVec(v, rotation, d->qvel, 3, 3);  // free joint: world linear velocity
  for (int k = 0; k < 3; ++k) state.lin_vel[k] = v[k];
  for (int k = 0; k < 3; ++k) state.ang_vel[k] = d->qvel[3 + k];  // already in the base frame
  mju_mulMatTVec(v, rotation, world_gravity, 3, 3);
  for (int k = 0; k < 3; ++k) state.gravity[k] = v[k];
  state.command = command_.velocity;
}

ObservationInput LocomotionEnv::observation_input() const {
  RewardState base;
  fill_base_state(base);
  ObservationInput in;
  in.lin_vel = base.lin_vel, in.ang_vel = base.ang_vel, in.gravity = base.gravity;
  in.command = command_.velocity;
  const auto& pose = default_joint_angles();
  for (int j = 0; j < kNumJoints; ++j) {
    in.joint_offset[j] = data_->qpos[7 + j] - pose[j];
    in.joint_vel[j] = data_->qvel[6 + j];
  }
  in.actions = actions_;
  for (int k = 0; k < 3; ++k) in.base_position[k] = data_->qpos[k];
  in.yaw = yaw_of(data_->qpos + 3);
  in.beta = command_.beta;
  return in;
}

// The state the reward terms read after a policy step; updates the contacts and air times.
RewardState LocomotionEnv::reward_state() {
  RewardState state;
  fill_base_state(state);
  state.dt = world_->policy_dt;
  for (int j = 0; j < kNumJoints; ++j) {
    state.dof_vel[j] = data_->qvel[6 + j];
    state.last_dof_vel[j] = last_dof_vel_[j];
    state.actions[j] = actions_[j], state.last_actions[j] = last_actions_[j];
    state.torques[j] = torques_[j];
  }
  last_dof_vel_ = state.dof_vel;
  base_contact_ |=
      contacts_.read(model_, data_.get(), world_->index, config_.rewards, world_->policy_dt, state);
  return state;
}

// The terms (the torque / joint-motion ones scaled by the penalty curriculum), their episode
// sums, and the reward they combine into.
double LocomotionEnv::reward(const RewardState& state) {
  const auto& rc = config_.rewards;
  const double curriculum = penalty_factor(rc, lifetime_steps_);
  const auto& terms = world_->terms;
  for (size_t k = 0; k < terms.size(); ++k) {
    term_values_[k] =
        terms[k].scale * terms[k].function(state, rc) * (terms[k].curriculum ? curriculum : 1.0);
    term_sums_[k] += term_values_[k];
  }
  const double reward = combine_rewards(terms, term_values_, rc, command_.beta);
  // what evaluations score every method on: the reward without a baseline's shaping
  original_return_ +=
      rc.shaping == RewardShaping::kNone ? reward : original_reward(term_values_, rc);
  return reward;
}

// New commands and beta, and pushes, on their schedules (training only).
void LocomotionEnv::run_schedules(Rng& rng) {
  const double interval = config_.commands.resampling_time / world_->policy_dt;
  if (!world_->options.evaluation && steps_ % std::max(1L, std::lround(interval)) == 0) {
    resample_command(rng);
  }
  const auto& dr = config_.domain_rand;
  const long push_every = std::max(1L, std::lround(dr.push_interval / world_->policy_dt));
  if (world_->randomize && dr.push && steps_ % push_every == 0) push_robot(data_.get(), dr, rng);
}

bool LocomotionEnv::outside_terrain() const {
  const HeightField* f = world_->field();
  if (!f) return false;
  const double margin = 1.0;  // m
  const double x = data_->qpos[0] - f->x0, y = data_->qpos[1] - f->y0;
  return x < margin || y < margin || x > (f->nx - 1) * f->resolution - margin ||
         y > (f->ny - 1) * f->resolution - margin;
}

Env::StepResult LocomotionEnv::step(const float* action, Rng& rng) {
  const auto start = std::chrono::steady_clock::now();
  simulate(action);
  profile_.physics_s += seconds_since(start);
  ++steps_, ++lifetime_steps_, ++profile_.steps;

  command_.follow_heading(yaw_of(data_->qpos + 3), config_.commands);
  const RewardState state = reward_state();
  StepResult result;
  result.reward = static_cast<float>(reward(state));
  const auto& command = command_.velocity;
  lin_vel_error_sum_ += std::hypot(command[0] - state.lin_vel[0], command[1] - state.lin_vel[1]);
  ang_vel_error_sum_ += std::abs(command[2] - state.ang_vel[2]);
  collision_points_ += state.collision_points;
  collision_bodies_ += state.collision_bodies;
  run_schedules(rng);

  // leaving the terrain is a timeout: nothing the robot did wrong
  result.terminated = base_contact_ || unstable_;
  if (result.terminated) result.reward += static_cast<float>(config_.rewards.termination);
  result.timed_out = steps_ >= world_->max_steps || outside_terrain();
  if (!unstable_) {
    const auto observe_start = std::chrono::steady_clock::now();
    observe_now(rng);
    profile_.observation_s += seconds_since(observe_start);
  }
  profile_.total_s += seconds_since(start);
  return result;
}

void LocomotionEnv::observe(float* obs) const { std::copy(obs_.begin(), obs_.end(), obs); }

void LocomotionEnv::episode_metrics(double* out) const {
  const double steps = std::max(1, steps_);
  out[0] = level_;
  out[1] = lin_vel_error_sum_ / steps;
  out[2] = ang_vel_error_sum_ / steps;
  out[3] = base_contact_;
  out[4] = unstable_;
  out[5] = overflow_steps_ / steps;
  out[6] = collision_points_ / steps;
  out[7] = collision_bodies_ / steps;
  // per-term sums per second of the full episode length (legged_gym's episode/rew_ logs)
  out[8] = original_return_;
  for (size_t k = 0; k < term_sums_.size(); ++k)
    out[9 + k] = term_sums_[k] / config_.episode_length;
}

}  // namespace dppo
