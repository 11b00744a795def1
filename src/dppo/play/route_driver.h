// Robots of a PlaySession sent along a route: each robot's command from its waypoint follower
// (nav/follower.h), its beta from its planner (nav/planner.h), once per policy step. `dppo
// navigate` measures it; `dppo play --route` and `dppo record --route` show it.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dppo/config/train_config.h"
#include "dppo/nav/follower.h"
#include "dppo/nav/planner.h"
#include "dppo/nav/route.h"
#include "dppo/play/play_session.h"

namespace dppo {

// A route checked against a policy, with where it starts and how long it may take.
struct PreparedRoute {
  Route route;
  Point2 start;
  SpawnPose scene_start;  // where the scene puts robots: their start offsets are from it
  double time_limit = 0;
};

// Loads the route file and checks it before anything is simulated: its scene exists, its
// waypoints lie on the scene's terrain, its segments' betas inside the policy's trained range.
// Throws ConfigError naming the file and the key.
PreparedRoute prepare_route(const std::string& path, const TrainConfig& config, uint64_t seed);

// Start offsets (from the scene's start, SessionOptions::start_offsets) of `robots` robots at
// the route's start: uniform noise of +-noise m on x and y and +-noise / 3 rad on the yaw.
std::vector<SpawnPose> route_starts(const PreparedRoute& route, int robots, double noise,
                                    uint64_t seed);

class RouteDriver {
 public:
  // One planner per robot; `toggle`, if given, is the planner toggle_planner() swaps in.
  RouteDriver(const PreparedRoute& route, const FollowerConfig& follower,
              std::vector<PlannerSpec> planners, std::optional<PlannerSpec> toggle = {});
  ~RouteDriver();

  // Before a policy step: the robot's command from its follower and, unless it has reached the
  // goal (then it stands), its beta from its planner, read from the critic at the robot's state.
  void drive(int robot, const PlaySession& session, TeleopState& state);

  int robots() const { return static_cast<int>(followers_.size()); }
  bool done(int robot) const { return followers_[robot].done(); }
  const WaypointFollower& follower(int robot) const { return followers_[robot]; }
  double tail(int robot) const { return tails_[robot]; }  // CVaR 10% at the last drive
  // "critic: cautious (tail 1.21, threshold 2.30)": the planner and why it chose the last beta
  std::string explain(int robot) const;

  // Swaps the robot's planner for the toggle planner, or back to its own (both start afresh).
  void toggle_planner(int robot);
  void reset();             // followers and planners start over (the robots went back to the start)
  void restart(int robot);  // one robot's follower and planner start over

 private:
  const PlannerSpec& active_spec(int robot) const;

  PreparedRoute route_;
  FollowerConfig follower_config_;
  std::vector<PlannerSpec> specs_;
  std::optional<PlannerSpec> toggle_;
  std::vector<uint8_t> toggled_;
  std::vector<WaypointFollower> followers_;
  std::vector<std::unique_ptr<Planner>> planners_;
  std::vector<double> tails_;
};

// A view (play, record) that follows view.route: sets view.session's scene and robot starts
// from the route file and returns the driver, one robot per planner of view.planners (default:
// critic; "critic" is also what RouteDriver::toggle_planner swaps in); nullptr without a route.
// time_limit, if given, receives the route's time limit.
std::unique_ptr<RouteDriver> prepare_view_route(ViewOptions& view, double* time_limit = nullptr);

// Drives a view's robots: a robot that fell and restarted at the start follows the route anew;
// the driver's explanations go into state.notes for the overlay.
void drive_view(RouteDriver& driver, const PlaySession& session, std::vector<int>& falls_seen,
                TeleopState& state);

// The lower tail the profiles and the overlay report, for every planner.
constexpr double kTraceAlpha = 0.1;

}  // namespace dppo
