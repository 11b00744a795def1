#include "dppo/tasks/locomotion/rewards.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "dppo/risk/distortion.h"

namespace dppo {

namespace {

template <size_t N>
double squared_norm(const std::array<double, N>& v) {
  return std::inner_product(v.begin(), v.end(), v.begin(), 0.0);
}
template <size_t N>
double squared_distance(const std::array<double, N>& a, const std::array<double, N>& b) {
  double sum = 0;
  for (size_t i = 0; i < N; ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return sum;
}

double tracking_lin_vel(const RewardState& s, const RewardsConfig& c) {
  const double error =
      std::pow(s.command[0] - s.lin_vel[0], 2) + std::pow(s.command[1] - s.lin_vel[1], 2);
  return std::exp(-error / c.tracking_sigma);
}
double tracking_ang_vel(const RewardState& s, const RewardsConfig& c) {
  return std::exp(-std::pow(s.command[2] - s.ang_vel[2], 2) / c.tracking_sigma);
}
double lin_vel_z(const RewardState& s, const RewardsConfig&) { return s.lin_vel[2] * s.lin_vel[2]; }
double ang_vel_xy(const RewardState& s, const RewardsConfig&) {
  return s.ang_vel[0] * s.ang_vel[0] + s.ang_vel[1] * s.ang_vel[1];
}
double orientation(const RewardState& s, const RewardsConfig&) {
  return s.gravity[0] * s.gravity[0] + s.gravity[1] * s.gravity[1];
}
double torques(const RewardState& s, const RewardsConfig&) { return squared_norm(s.torques); }
double dof_acc(const RewardState& s, const RewardsConfig&) {
  return squared_distance(s.dof_vel, s.last_dof_vel) / (s.dt * s.dt);
}
double action_rate(const RewardState& s, const RewardsConfig&) {
  return squared_distance(s.actions, s.last_actions);
}
// sum of (air time - target) over feet touching down; nothing while the command is to stand
double feet_air_time(const RewardState& s, const RewardsConfig& c) {
  if (std::hypot(s.command[0], s.command[1]) <= 0.1) return 0.0;
  double sum = 0;
  for (double t : s.touchdown_air_time) sum += t > 0 ? t - c.feet_air_time_target : 0.0;
  return sum;
}
double collision(const RewardState& s, const RewardsConfig&) { return s.collision_cost; }
double alive(const RewardState&, const RewardsConfig&) { return 1.0; }

struct TermDefinition {
  const char* name;
  RewardFunction function;
  double RewardScales::*scale;
  bool curriculum;
};

const std::vector<TermDefinition>& definitions() {
  static const std::vector<TermDefinition> list = {
      {"tracking_lin_vel", &tracking_lin_vel, &RewardScales::tracking_lin_vel, false},
      {"tracking_ang_vel", &tracking_ang_vel, &RewardScales::tracking_ang_vel, false},
      {"lin_vel_z", &lin_vel_z, &RewardScales::lin_vel_z, false},
      {"ang_vel_xy", &ang_vel_xy, &RewardScales::ang_vel_xy, false},
      {"orientation", &orientation, &RewardScales::orientation, false},
      {"torques", &torques, &RewardScales::torques, true},
      {"dof_acc", &dof_acc, &RewardScales::dof_acc, true},
      {"action_rate", &action_rate, &RewardScales::action_rate, true},
      {"feet_air_time", &feet_air_time, &RewardScales::feet_air_time, false},
      {"collision", &collision, &RewardScales::collision, false},
      {"alive", &alive, &RewardScales::alive, false},
  };
  return list;
}

}  // namespace

std::vector<RewardTerm> reward_terms(const RewardsConfig& config, double dt) {
  std::vector<RewardTerm> terms;
  for (const auto& d : definitions()) {
    const double scale = config.scales.*d.scale;
    if (scale != 0.0) terms.push_back({d.name, d.function, scale * dt, d.curriculum});
  }
  return terms;
}

std::vector<std::string> reward_term_names() {
  std::vector<std::string> names;
  for (const auto& d : definitions()) names.push_back(d.name);
  return names;
}

std::optional<RewardShapingBaseline> locomotion_shaping(const RewardsConfig& config) {
  switch (config.shaping) {
    case RewardShaping::kPpo1:
      return RewardShapingBaseline{"ppo1", {0.0, 0.5, 1.0, 1.5, 2.0}};
    case RewardShaping::kPpo2:
      return RewardShapingBaseline{"ppo2", {-0.25, -0.125, 0.0, 0.125, 0.25}};
    case RewardShaping::kNone:
      break;
  }
  return std::nullopt;
}

double original_reward(const std::vector<double>& values, const RewardsConfig& config) {
  double total = 0;
  for (double v : values) total += v;
  return config.only_positive ? std::max(total, 0.0) : total;
}

double combine_rewards(const std::vector<RewardTerm>& terms, const std::vector<double>& values,
                       const RewardsConfig& config, double beta) {
  double total = 0;
  if (config.shaping == RewardShaping::kPpo2) {
    // the terms are a uniform mixture of Diracs; its Wang-distorted mean, times the count so
    // that beta = 0 gives the plain sum
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    const auto weights =
        distortion_weights(RiskMetric::kWang, beta, static_cast<int>(sorted.size()));
    for (size_t k = 0; k < sorted.size(); ++k) total += weights[k] * sorted[k];
    total *= static_cast<double>(sorted.size());
  } else {
    for (size_t k = 0; k < terms.size(); ++k) {
      const bool scaled =
          config.shaping == RewardShaping::kPpo1 && terms[k].name == "tracking_lin_vel";
      total += scaled ? beta * values[k] : values[k];
    }
  }
  return config.only_positive ? std::max(total, 0.0) : total;
}

}  // namespace dppo
