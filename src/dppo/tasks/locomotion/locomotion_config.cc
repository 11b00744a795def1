#include "dppo/tasks/locomotion/locomotion_config.h"

#include "dppo/tasks/locomotion/terrain.h"

namespace dppo {

namespace {

// "" (the proportions decide) or one terrain type for every column
std::vector<std::string> terrain_type_choices() {
  std::vector<std::string> names = {""};
  for (int k = 0; k <= static_cast<int>(TerrainType::kStep); ++k) {
    names.push_back(terrain_type_name(static_cast<TerrainType>(k)));
  }
  return names;
}

}  // namespace

std::vector<Field> locomotion_fields(LocomotionConfig& c) {
  auto& t = c.terrain;
  auto& ctl = c.control;
  auto& cmd = c.commands;
  auto& ph = c.physics;
  auto& r = c.rewards;
  auto& s = c.rewards.scales;
  auto& n = c.noise;
  auto& dr = c.domain_rand;
  const std::string scale = "reward scale per second (x policy dt), 0 drops the term: ";
  return {
      {"locomotion.robot",
       &c.robot,
       "robot model: anymal_c (ANYbotics' URDF, legged_gym's) | anymal_c_like (the model of the "
       "runs kept from before the URDF)",
       -kInf,
       kInf,
       {"anymal_c", "anymal_c_like"}},
      {"locomotion.episode_length", &c.episode_length, "s, episode length before a timeout", 0.02,
       1e6},
      {"locomotion.eval_robots_per_tile", &c.eval_robots_per_tile,
       "evaluation: robots spawned per terrain tile", 1, 1e6},
      {"locomotion.eval_randomize", &c.eval_randomize,
       "evaluation keeps training's randomisation, noise and pushes (robustness test)"},
      {"locomotion.terrain.rows", &t.rows, "difficulty levels (rows of tiles)", 1, 1000},
      {"locomotion.terrain.cols", &t.cols, "columns of tiles, each of one type", 1, 1000},
      {"locomotion.terrain.tile_length", &t.tile_length, "m, tile size along x", 1, 100},
      {"locomotion.terrain.tile_width", &t.tile_width, "m, tile size along y", 1, 100},
      {"locomotion.terrain.border", &t.border, "m, flat border around the tiles", 1, 100},
      {"locomotion.terrain.horizontal_scale", &t.horizontal_scale, "m between height samples", 0.01,
       1},
      {"locomotion.terrain.vertical_scale", &t.vertical_scale, "m, height rounding", 1e-4, 1},
      {"locomotion.terrain.platform_size", &t.platform_size, "m, flat square at tile centres", 0,
       100},
      {"locomotion.terrain.proportions", &t.proportions,
       "shares of smooth_slope, rough_slope, stairs_up, stairs_down, discrete, stepping_stones, "
       "gaps, pit[, flat[, tall_step]]",
       0, 1e6},
      {"locomotion.terrain.type", &t.type,
       "one type for every column (overrides proportions); '' = proportions", -kInf, kInf,
       terrain_type_choices()},
      {"locomotion.terrain.step_height", &t.step_height, "m, height of the 'step' type", -2, 2},
      {"locomotion.terrain.tall_step_heights", &t.tall_step_heights,
       "m, [min, max] wall height of the 'tall_step' type, drawn per tile", 0, 2},
      {"locomotion.terrain.curriculum", &t.curriculum, "move robots between levels by distance"},
      {"locomotion.terrain.max_init_level", &t.max_init_level, "robots start on levels 0..this", 0,
       1000},
      {"locomotion.control.kp", &ctl.kp, "N m / rad, PD stiffness", 0, 1e4},
      {"locomotion.control.kd", &ctl.kd, "N m s / rad, PD damping", 0, 1e4},
      {"locomotion.control.torque_limit", &ctl.torque_limit, "N m", 0, 1e4},
      {"locomotion.control.velocity_limit", &ctl.velocity_limit,
       "rad/s where the driving torque reaches 0 (linear torque-speed line; 0 = none)", 0, 1e4},
      {"locomotion.control.action_scale", &ctl.action_scale, "rad per unit action", 0, 10},
      {"locomotion.control.sim_dt", &ctl.sim_dt, "s, physics step", 1e-4, 0.05},
      {"locomotion.control.decimation", &ctl.decimation, "physics steps per policy step", 1, 100},
      {"locomotion.control.actuator",
       &ctl.actuator,
       "actuator model: lstm (legged_gym's learned ANYdrive network) | pd | network",
       -kInf,
       kInf,
       {"lstm", "pd", "network"}},
      {"locomotion.control.actuator_network", &ctl.actuator_network,
       "TorchScript file of the actuator network: lstm, an LSTM(2, 8, 2) + Linear(8, 1) module "
       "as legged_gym's (empty: its ANYdrive v3 network, built in); network, [12, 6] (3 errors, "
       "3 velocities) -> 12 torques"},
      {"locomotion.physics.cone",
       &ph.cone,
       "MuJoCo friction cones",
       -kInf,
       kInf,
       {"elliptic", "pyramidal"}},
      {"locomotion.physics.solver",
       &ph.solver,
       "MuJoCo constraint solver",
       -kInf,
       kInf,
       {"newton", "cg", "pgs"}},
      {"locomotion.physics.iterations", &ph.iterations, "solver iterations per physics step", 1,
       1000},
      {"locomotion.physics.tolerance", &ph.tolerance, "solver tolerance", 0, 1},
      {"locomotion.physics.impratio", &ph.impratio, "frictional / normal constraint impedance",
       1e-3, 1e6},
      {"locomotion.physics.max_contacts", &ph.max_contacts,
       "contacts per robot and step (MuJoCo's nconmax); beyond it contacts are dropped", 8, 10000},
      {"locomotion.physics.friction",
       &ph.friction,
       "contacts with friction: all | feet (thigh, shank and base contacts frictionless)",
       -kInf,
       kInf,
       {"all", "feet"}},
      {"locomotion.physics.collider",
       &ph.collider,
       "feet against the terrain: mujoco (MPR against prisms) | dppo (exact sphere-triangle test)",
       -kInf,
       kInf,
       {"mujoco", "dppo"}},
      {"locomotion.physics.armature", &ph.armature,
       "kg m^2 of armature on each leg joint; negative keeps the model file's (anymal_c 0, "
       "anymal_c_like 0.01)",
       -1, 10},
      {"locomotion.commands.resampling_time", &cmd.resampling_time, "s between new commands", 0.02,
       1e6},
      {"locomotion.commands.lin_vel_x", &cmd.lin_vel_x, "m/s, [min, max] forward command", -10, 10},
      {"locomotion.commands.lin_vel_y", &cmd.lin_vel_y, "m/s, [min, max] lateral command", -10, 10},
      {"locomotion.commands.heading", &cmd.heading, "rad, [min, max] heading command", -10, 10},
      {"locomotion.commands.heading_gain", &cmd.heading_gain, "yaw rate per rad of heading error",
       0, 100},
      {"locomotion.commands.max_yaw_rate", &cmd.max_yaw_rate, "rad/s", 0, 100},
      {"locomotion.commands.min_speed", &cmd.min_speed, "m/s, smaller xy commands become 0", 0, 10},
      {"locomotion.commands.eval_lin_vel_x", &cmd.eval_lin_vel_x,
       "m/s, the fixed forward command in evaluation", -10, 10},
      {"locomotion.rewards.scales.tracking_lin_vel", &s.tracking_lin_vel,
       scale + "exp(-|v_xy - cmd|^2 / sigma)", -1e6, 1e6},
      {"locomotion.rewards.scales.tracking_ang_vel", &s.tracking_ang_vel,
       scale + "exp(-(w_z - cmd)^2 / sigma)", -1e6, 1e6},
      {"locomotion.rewards.scales.lin_vel_z", &s.lin_vel_z, scale + "v_z^2", -1e6, 1e6},
      {"locomotion.rewards.scales.ang_vel_xy", &s.ang_vel_xy, scale + "|w_xy|^2", -1e6, 1e6},
      {"locomotion.rewards.scales.orientation", &s.orientation, scale + "|g_xy|^2", -1e6, 1e6},
      {"locomotion.rewards.scales.torques", &s.torques, scale + "|tau|^2 (curriculum)", -1e6, 1e6},
      {"locomotion.rewards.scales.dof_acc", &s.dof_acc, scale + "|joint acc|^2 (curriculum)", -1e6,
       1e6},
      {"locomotion.rewards.scales.action_rate", &s.action_rate,
       scale + "|a - a_prev|^2 (curriculum)", -1e6, 1e6},
      {"locomotion.rewards.scales.feet_air_time", &s.feet_air_time,
       scale + "sum of (air time - target) at touchdown", -1e6, 1e6},
      {"locomotion.rewards.scales.collision", &s.collision,
       scale + "thigh/shank contacts by impact force", -1e6, 1e6},
      {"locomotion.rewards.scales.alive", &s.alive, scale + "1 per second alive", -1e6, 1e6},
      {"locomotion.rewards.tracking_sigma", &r.tracking_sigma, "tracking reward width", 1e-6, 1e6},
      {"locomotion.rewards.feet_air_time_target", &r.feet_air_time_target, "s", 0, 100},
      {"locomotion.rewards.collision_force", &r.collision_force,
       "N, a contact costs 1 + |F| / this", 1e-3, 1e9},
      {"locomotion.rewards.collision_max", &r.collision_max, "cap of one contact's cost", 0, 1e9},
      {"locomotion.rewards.only_positive", &r.only_positive, "clip the summed reward at 0"},
      {"locomotion.rewards.termination", &r.termination,
       "reward of a fall (not a timeout), after the clip; 0 = the paper", -1e6, 1e6},
      {"locomotion.rewards.penalty_start", &r.penalty_start,
       "curriculum: initial factor of the torque / joint motion penalties", 0, 1},
      {"locomotion.rewards.penalty_steps", &r.penalty_steps,
       "curriculum: policy steps per env until the penalties reach full scale", 0, 1e9},
      choice_field("locomotion.rewards.shaping", &r.shaping, kRewardShapingNames,
                   "reward-shaping baseline: none | ppo1 (tracking x beta) | ppo2 (Wang over the "
                   "terms)"),
      {"locomotion.noise.enabled", &n.enabled, "observation noise while training"},
      {"locomotion.noise.level", &n.level, "factor on every noise scale", 0, 100},
      {"locomotion.noise.lin_vel", &n.lin_vel, "m/s", 0, 100},
      {"locomotion.noise.ang_vel", &n.ang_vel, "rad/s", 0, 100},
      {"locomotion.noise.gravity", &n.gravity, "projected gravity", 0, 100},
      {"locomotion.noise.dof_pos", &n.dof_pos, "rad", 0, 100},
      {"locomotion.noise.dof_vel", &n.dof_vel, "rad/s", 0, 100},
      {"locomotion.noise.height", &n.height, "m", 0, 100},
      {"locomotion.domain_rand.friction", &dr.friction, "[min, max] terrain friction", 0, 100},
      {"locomotion.domain_rand.added_mass", &dr.added_mass, "kg, [min, max] added base mass", -100,
       100},
      {"locomotion.domain_rand.model_buckets", &dr.model_buckets,
       "randomised model copies (friction, mass); 0 = none", 0, 4096},
      {"locomotion.domain_rand.push", &dr.push, "random pushes"},
      {"locomotion.domain_rand.push_interval", &dr.push_interval, "s between pushes", 0.02, 1e6},
      {"locomotion.domain_rand.push_velocity", &dr.push_velocity, "m/s, largest xy kick", 0, 100},
  };
}

namespace {

void check_range_pair(const std::vector<double>& range, const std::string& key) {
  if (range.size() != 2 || range[0] > range[1]) {
    throw ConfigError("config: key '" + key + "': expected [min, max] with min <= max");
  }
}

}  // namespace

void validate_locomotion(const LocomotionConfig& c) {
  check_range_pair(c.commands.lin_vel_x, "locomotion.commands.lin_vel_x");
  check_range_pair(c.commands.lin_vel_y, "locomotion.commands.lin_vel_y");
  check_range_pair(c.commands.heading, "locomotion.commands.heading");
  check_range_pair(c.terrain.tall_step_heights, "locomotion.terrain.tall_step_heights");
  check_range_pair(c.domain_rand.friction, "locomotion.domain_rand.friction");
  check_range_pair(c.domain_rand.added_mass, "locomotion.domain_rand.added_mass");
  double total = 0;
  for (double p : c.terrain.proportions) total += p;
  const size_t shares = c.terrain.proportions.size();
  if (shares < kNumProportionTypes - 2 || shares > kNumProportionTypes || total <= 0) {
    throw ConfigError(
        "config: key 'locomotion.terrain.proportions': expected 8 to 10 non-negative shares "
        "(smooth_slope, rough_slope, stairs_up, stairs_down, discrete, stepping_stones, gaps, pit"
        "[, flat[, tall_step]]) with a positive sum");
  }
  if (c.control.actuator == "network" && c.control.actuator_network.empty()) {
    throw ConfigError(
        "config: key 'locomotion.control.actuator_network': required when "
        "locomotion.control.actuator = network");
  }
}

}  // namespace dppo
