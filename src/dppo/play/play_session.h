// The robots a viewer or a recording shows: one locomotion env per robot on a play scene, side by
// side, driven by a trained policy (deterministic action) under the operator's command and betas.
// LibTorch stays inside the .cc file.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "dppo/play/teleop.h"
#include "dppo/tasks/locomotion/locomotion_env.h"
#include "dppo/tasks/locomotion/scenes.h"

namespace dppo {

struct PolicyInfo {
  std::string checkpoint, task, algorithm;
  int64_t iteration = 0;
  RiskMetric metric = RiskMetric::kNeutral;
  BetaRange beta{0, 0};  // the range the policy was trained on
  double gamma = 0.99;   // the discount it was trained with
};

// The critic's value distribution for a robot's current state.
struct ValueDistribution {
  std::vector<double> quantiles;  // ascending; one value for an expected-value critic
  double mean = 0;                // the risk-neutral value
  double risk_value = 0;          // the metric at the robot's beta (what the policy optimises)
};

struct SessionOptions {
  std::string checkpoint;
  std::string scene = "flat";
  int robots = 1;
  double spacing = 1.5;      // m between robots
  double fallen_hold = 2.0;  // s a fallen robot lies before it restarts
  uint64_t seed = 1;
  // if set, one robot at each offset (x, y, yaw) from the scene's start, instead of side by side
  std::vector<SpawnPose> start_offsets;
  // `key=value` overrides of the checkpoint's config for the simulated world (a weaker robot,
  // other terrain): the policy is the trained one, the world around it changes
  std::vector<std::string> world_overrides;
  // actions drawn as in training instead of the mean (the default; what a deployed robot runs)
  bool stochastic = false;
  // threads stepping the robots' physics (1: the caller only; 0: every core); the results do not
  // depend on it
  int threads = 1;
};

class PlaySession {
 public:
  // Throws std::runtime_error for an unreadable checkpoint or a task without a robot.
  explicit PlaySession(const SessionOptions& options);
  ~PlaySession();

  const PolicyInfo& info() const;
  const PlayScene& scene() const;
  int robots() const;
  const mjModel* model() const;  // the scene's model, shared by every robot
  const mjData* data(int robot) const;
  mjData* data(int robot);  // MuJoCo's visualiser takes non-const data
  double time() const;      // simulated seconds since the last reset
  int falls(int robot) const;
  bool fallen(int robot) const;
  double reward(int robot) const;  // the training reward of the robot's last step

  void reset();  // every robot back to its start, fall counts kept
  // One policy step (50 Hz by default) of every robot under state's command and betas.
  void step(const TeleopState& state);
  ValueDistribution value_distribution(int robot, double beta) const;
  double policy_dt() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// What a viewer or a recording shows.
struct ViewOptions {
  SessionOptions session;
  std::vector<double> betas;        // one robot per beta; empty: one robot at the neutral beta
  std::array<double, 3> command{};  // the initial (vx, vy, yaw rate) command, within teleop limits
  int width = 1280, height = 720;
  bool overlay = true;
  // a route file the robots follow (nav/route.h; play/route_driver.h): one robot per planner
  // (fixed:BETA, segments, critic; default critic), betas set by the planners
  std::string route;
  std::vector<std::string> planners;
};

// The initial teleoperation state of a view: the betas (checked against the policy's range).
TeleopState initial_state(const ViewOptions& options, const PolicyInfo& info);
// Robots a view shows.
inline int view_robots(const ViewOptions& options) {
  const size_t robots = options.route.empty() ? options.betas.size() : options.planners.size();
  return robots == 0 ? 1 : static_cast<int>(robots);
}

// How risk-averse beta is under a metric, in [-1, 1]: 2 (g_beta(0.5) - 0.5), > 0 averse,
// < 0 seeking, 0 neutral; it colours the robots.
double risk_aversion(RiskMetric metric, double beta);

}  // namespace dppo
