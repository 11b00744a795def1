// Configuration of the quadruped locomotion task ("locomotion.*"), grouped like legged_gym
// (terrain, commands, rewards, noise, domain randomisation, control), its keys and their checks.
// Defaults are legged_gym's ANYmal C rough setup (legged_gym/envs/anymal_c/, docs/quadruped.md)
// unless a comment says otherwise.
#pragma once

#include <string>
#include <vector>

#include "dppo/util/field.h"

namespace dppo {

struct TerrainConfig {
  int rows = 10;                  // difficulty levels, level l has difficulty l / rows
  int cols = 20;                  // columns, each of one type
  double tile_length = 8.0;       // m, along x
  double tile_width = 8.0;        // m, along y
  double border = 5.0;            // m of flat ground around the tiles
  double horizontal_scale = 0.1;  // m between height samples
  double vertical_scale = 0.005;  // m, heights are rounded to this
  double platform_size = 3.0;     // m, flat square at each tile centre
  // proportions of smooth slope, rough slope, stairs up, stairs down, discrete obstacles,
  // stepping stones, gaps, pit (legged_gym's eight types, in its order) and flat (optional ninth
  // share). The paper trains on seven types; legged_gym's default mix {0.1, 0.1, 0.35, 0.25, 0.2}
  // has five. Ours drops stepping stones and adds gaps and legged_gym's pit (climbing out of a pit
  // 0-0.9 m deep), the one type whose walls reach the heights of the paper's step-up test (27 and
  // 41 cm) and barrier (55 cm): legged_gym's stairs stop at 21 cm and its obstacles at 23 cm, so a
  // critic trained only on them has never seen a fall from a tall step. Of 20 columns: 2 smooth
  // slopes (one rising, one falling, as legged_gym), 2 rough slopes, 5 stairs up, 4 stairs down,
  // 3 discrete, 2 gaps, 2 pits. An optional tenth share: tall steps (a training variant of the
  // critic's study, experiments/critic_training.sh tall_steps).
  std::vector<double> proportions = {0.1, 0.1, 0.25, 0.2, 0.15, 0.0, 0.1, 0.1, 0.0};
  std::string type;           // if set, every column has this type (e.g. stairs_up, step)
  double step_height = 0.27;  // m, height of the single step of type "step"
  // m, range of the wall heights of type "tall_step", drawn per tile: the step-up test's 27 and
  // 41 cm, the course's 55 cm barrier
  std::vector<double> tall_step_heights = {0.15, 0.60};
  bool curriculum = true;  // move robots between levels by distance walked
  int max_init_level = 5;  // robots start on levels [0, max_init_level]
};

struct ControlConfig {
  double kp = 80.0;            // N m / rad
  double kd = 2.0;             // N m s / rad
  double torque_limit = 80.0;  // N m
  // rad/s; > 0: a motor's torque-speed line, the driving torque falls linearly from torque_limit
  // at rest to 0 at this joint speed (legged_gym and the authors: none, 0)
  double velocity_limit = 0.0;
  double action_scale = 0.5;  // rad per unit action, around the default pose
  double sim_dt = 0.005;      // s
  int decimation = 4;         // sim steps per policy step (50 Hz)
  // lstm: legged_gym's learned actuator (a 2-layer LSTM per joint, lstm_actuator.h) | pd |
  // network (a TorchScript MLP over a history of errors and velocities, actuator.h)
  std::string actuator = "lstm";
  // the network's TorchScript file; for lstm, empty = legged_gym's ANYdrive v3 network
  // (assets/robots/anymal_c/anydrive_v3_lstm.pt, compiled in)
  std::string actuator_network;
};

// MuJoCo's solver and contact settings, applied to the model file's. Defaults: the model file's
// (elliptic cones, Newton, 20 iterations, tolerance 1e-8, impratio 100, friction at every contact).
// MuJoCo Playground's Go1: pyramidal cones, 1 iteration, friction at the feet only
// (docs/physics.md).
struct PhysicsConfig {
  std::string cone = "elliptic";  // elliptic | pyramidal friction cones
  std::string solver = "newton";  // newton | cg | pgs
  int iterations = 20;            // solver iterations per physics step (at most)
  double tolerance = 1e-8;        // solver stops below this improvement
  double impratio = 100;          // frictional to normal constraint impedance
  // all: every robot-terrain contact has friction (condim 3); feet: thigh, shank and base
  // contacts are frictionless (condim 1), feet keep condim 3
  std::string friction = "all";
  // contacts a robot's step can hold (MuJoCo's nconmax; the model file's 40): contacts beyond it
  // are dropped, and the steps where that happened are counted (episode metric contact_overflow)
  int max_contacts = 40;
  // the foot spheres against the terrain: mujoco (MPR against the prism under each triangle) |
  // dppo (the exact closest point of each triangle; terrain_collider.h)
  std::string collider = "mujoco";
  // kg m^2 of rotor inertia on each leg joint (MuJoCo's armature); negative keeps the model
  // file's: 0 for anymal_c (the URDF has none), 0.01 for anymal_c_like
  double armature = -1;
};

struct CommandsConfig {
  double resampling_time = 10.0;                                        // s
  std::vector<double> lin_vel_x = {-1.0, 1.0};                          // m/s
  std::vector<double> lin_vel_y = {-1.0, 1.0};                          // m/s
  std::vector<double> heading = {-3.14159265358979, 3.14159265358979};  // rad
  double heading_gain = 0.5;  // yaw rate = clip(gain * heading error, -max_yaw_rate, max_yaw_rate)
  double max_yaw_rate = 1.0;  // rad/s
  double min_speed = 0.2;     // m/s, smaller xy commands are set to zero
  double eval_lin_vel_x = 1.0;  // m/s, the fixed forward command of evaluation
};

// Scales per second of the reward terms (multiplied by the policy dt); 0 removes a term.
struct RewardScales {
  double tracking_lin_vel = 1.0;
  double tracking_ang_vel = 0.5;
  double lin_vel_z = -2.0;
  double ang_vel_xy = -0.05;
  double orientation = 0.0;
  double torques = -1e-5;
  double dof_acc = -2.5e-7;
  double action_rate = -0.01;
  double feet_air_time = 1.0;
  double collision = -1.0;  // impact-force dependent (the paper), see RewardsConfig
  double alive = 1.0;       // the paper's alive reward (its scale is ours)
};

// The paper's reward-shaping baselines: none | ppo1 (tracking_lin_vel x beta, beta in [0, 2]) |
// ppo2 (the terms as Diracs, Wang-distorted mean, beta in [-0.25, 0.25])
enum class RewardShaping { kNone, kPpo1, kPpo2 };
inline constexpr EnumNames<RewardShaping, 3> kRewardShapingNames{
    {{{RewardShaping::kNone, "none"},
      {RewardShaping::kPpo1, "ppo1"},
      {RewardShaping::kPpo2, "ppo2"}}}};

struct RewardsConfig {
  RewardScales scales;
  double tracking_sigma = 0.25;       // tracking reward exp(-error^2 / sigma)
  double feet_air_time_target = 0.5;  // s
  // a thigh or shank contact costs 1 + |F| / collision_force (capped at collision_max), not 1
  double collision_force = 200.0;  // N
  double collision_max = 5.0;
  bool only_positive = true;  // clip the summed reward at 0 (legged_gym)
  // reward of a fall (an episode's end that is not a timeout), added after the clip as legged_gym
  // adds its termination term, and left out of the original reward that evaluations score; in
  // reward units (legged_gym's scale x dt). 0: the paper, whose fall costs only the alive reward
  double termination = 0.0;
  // curriculum on joint motion and torque penalties (torques, dof_acc, action_rate): their scale
  // grows linearly from penalty_start x to 1 x over penalty_steps policy steps of each env
  double penalty_start = 0.25;
  int penalty_steps = 24000;  // 1000 iterations of 24 steps
  RewardShaping shaping = RewardShaping::kNone;
};

struct NoiseConfig {
  bool enabled = true;  // uniform noise times the observation scale (never in evaluation)
  double level = 1.0;
  double lin_vel = 0.1;
  double ang_vel = 0.2;
  double gravity = 0.05;
  double dof_pos = 0.01;
  double dof_vel = 1.5;
  double height = 0.1;
};

struct DomainRandConfig {
  std::vector<double> friction = {0.5, 1.25};    // terrain friction range
  std::vector<double> added_mass = {-5.0, 5.0};  // kg on the base
  int model_buckets = 16;  // envs share this many model copies with randomised friction and mass
  bool push = true;
  double push_interval = 15.0;  // s
  double push_velocity = 1.0;   // m/s, uniform xy velocity kick
};

struct LocomotionConfig {
  // anymal_c: ANYbotics' URDF as legged_gym loads it (anymal_c.xml, 52.1 kg) | anymal_c_like: the
  // model written from public facts that every run kept before the URDF trained on (47.4 kg,
  // feet 7.5 cm nearer the base in x and 10 cm in y, configs/robots/anymal_c_like.toml)
  std::string robot = "anymal_c";
  TerrainConfig terrain;
  ControlConfig control;
  PhysicsConfig physics;
  CommandsConfig commands;
  RewardsConfig rewards;
  NoiseConfig noise;
  DomainRandConfig domain_rand;
  double episode_length = 20.0;  // s, then a timeout
  int eval_robots_per_tile = 72;
  // evaluation keeps training's randomisation, noise and pushes (a robustness test; the paper's
  // protocol, the default, has none: on flat ground every robot then walks the same trajectory)
  bool eval_randomize = false;
};

// The keys "locomotion.*" and the checks across them (throw ConfigError naming the key).
std::vector<Field> locomotion_fields(LocomotionConfig& c);
void validate_locomotion(const LocomotionConfig& c);

}  // namespace dppo
