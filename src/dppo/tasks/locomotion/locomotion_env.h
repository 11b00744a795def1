// The quadruped locomotion task (legged_gym's ANYmal C rough-terrain setup on MuJoCo): PD joint
// targets at 50 Hz, velocity commands and beta resampled every 10 s, terminations on base contact
// (and unstable simulation), timeouts at 20 s, terrain curriculum, domain randomisation.
// Two variants: locomotion_flat (plane, no height scan) and locomotion_rough (terrain + scan).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "dppo/env/vec_env.h"
#include "dppo/tasks/locomotion/actuator.h"
#include "dppo/tasks/locomotion/commands.h"
#include "dppo/tasks/locomotion/contacts.h"
#include "dppo/tasks/locomotion/observation.h"
#include "dppo/tasks/locomotion/rewards.h"
#include "dppo/tasks/task_interface.h"

namespace dppo {

// What every env of one batch shares, read-only while stepping.
struct LocomotionWorld {
  LocomotionConfig config;
  TaskOptions options;
  BetaRange beta_range;
  std::optional<Terrain> terrain;  // rough variant only
  std::vector<MjModelPtr> models;  // [0] nominal; [1..] randomised friction and base mass
  RobotIndex index;
  std::vector<RewardTerm> terms;
  bool randomize = true;  // domain randomisation, noise, pushes, random initial states
  double policy_dt = 0.02;
  int max_steps = 1000;

  bool height_scan = true;  // false: a blind (flat-trained) policy walks on the terrain
  const HeightField* field() const { return terrain ? &terrain->field : nullptr; }
  const HeightField* scanned_field() const { return height_scan ? field() : nullptr; }
};

std::shared_ptr<const LocomotionWorld> make_locomotion_world(const LocomotionConfig& config,
                                                             const TaskContext& context,
                                                             const TaskOptions& options,
                                                             bool rough);
// The same on a given terrain (a viewer's scene), or on a plane where terrain is empty; without
// height_scan the observations are the flat variant's even on a terrain.
std::shared_ptr<const LocomotionWorld> make_locomotion_world(const LocomotionConfig& config,
                                                             const TaskContext& context,
                                                             const TaskOptions& options,
                                                             std::optional<Terrain> terrain,
                                                             bool height_scan);
EnvSpec locomotion_spec(const LocomotionWorld& world);

// Where a viewer places a robot at every reset, instead of the task's spawn points.
struct SpawnPose {
  double x = 0, y = 0, yaw = 0;  // m, m, rad; the base starts 0.6 m above the terrain there
};

// Wall time spent in the parts of step(), accumulated over the env's life.
struct StepProfile {
  double physics_s = 0;      // actuator + mj_step x decimation
  double observation_s = 0;  // observation incl. height scan
  double total_s = 0;        // all of step() (the rest: contacts, rewards, commands)
  int64_t steps = 0;
};

class LocomotionEnv final : public Env {
 public:
  // `slot` is the env's index in its batch: in evaluation it picks the tile to spawn on.
  LocomotionEnv(std::shared_ptr<const LocomotionWorld> world, int slot);

  void reset(Rng& rng) override;
  StepResult step(const float* action, Rng& rng) override;
  void observe(float* obs) const override;
  void episode_metrics(double* out) const override;
  void set_trained_steps(int64_t steps) override { lifetime_steps_ = steps; }
  bool fix_beta(std::optional<double> beta) override;
  std::vector<int64_t> curriculum_state() const override { return {level_}; }
  void restore_curriculum_state(std::span<const int64_t> state) override;

  // for viewers and tests
  const mjModel* model() const { return model_; }
  const mjData* data() const { return data_.get(); }
  mjData* data() { return data_.get(); }  // e.g. to move the robot in a viewer
  void set_command(double vx, double vy, double yaw_rate) { command_.set(vx, vy, yaw_rate); }
  void set_beta(double beta) { command_.beta = beta; }
  void set_spawn(std::optional<SpawnPose> pose) { spawn_pose_ = pose; }
  double beta() const { return command_.beta; }
  int terrain_level() const { return level_; }
  const StepProfile& profile() const { return profile_; }

 private:
  void spawn(Rng& rng);
  void resample_command(Rng& rng);
  void simulate(const float* action);
  int buffer_full_warnings() const;  // MuJoCo's count of full contact / constraint buffers
  RewardState reward_state();
  double reward(const RewardState& state);
  void run_schedules(Rng& rng);
  bool outside_terrain() const;
  void update_curriculum(Rng& rng);
  void observe_now(Rng& rng);
  ObservationInput observation_input() const;
  void fill_base_state(RewardState& state) const;

  std::shared_ptr<const LocomotionWorld> world_;
  const LocomotionConfig& config_;
  int slot_;
  const mjModel* model_ = nullptr;
  MjDataPtr data_;
  std::unique_ptr<Actuator> actuator_;
  std::vector<float> obs_;

  // command, risk and episode state
  RobotCommand command_;
  int level_ = 0, column_ = 0;
  std::array<double, 3> origin_{};
  std::optional<SpawnPose> spawn_pose_;
  std::optional<double> fixed_beta_;  // fix_beta's, else the world's (options.beta)
  int steps_ = 0;
  int64_t lifetime_steps_ = 0;  // drives the penalty curriculum
  bool started_ = false;
  std::array<double, kNumJoints> actions_{}, last_actions_{}, last_dof_vel_{}, torques_{};
  ContactTracker contacts_;
  bool base_contact_ = false, unstable_ = false;
  int overflow_steps_ = 0;  // policy steps whose physics dropped contacts or constraints
  double lin_vel_error_sum_ = 0, ang_vel_error_sum_ = 0;
  int64_t collision_points_ = 0, collision_bodies_ = 0;  // summed over the episode's steps
  double original_return_ = 0;  // the episode's return under the unshaped reward
  std::vector<double> term_sums_, term_values_;
  StepProfile profile_;
};

std::unique_ptr<VecEnv> make_locomotion_flat(const LocomotionConfig& config,
                                             const TaskContext& context, const TaskOptions& options,
                                             int num_envs);
std::unique_ptr<VecEnv> make_locomotion_rough(const LocomotionConfig& config,
                                              const TaskContext& context,
                                              const TaskOptions& options, int num_envs);

}  // namespace dppo
