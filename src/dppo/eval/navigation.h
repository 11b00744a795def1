// Risk-aware navigation measured: robots sent along a route by the waypoint follower
// (nav/follower.h) while a planner (nav/planner.h) sets each robot's beta, N trials per planner
// and route from starts with noise. Per trial: reached the goal (within the time limit, without a
// fall), the time to it, a fall and the segment it happened on, or a stop (neither reached nor
// fell: a refusal on the segment where it stopped), and the beta and the critic's lower tail
// along the route.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "dppo/eval/cells.h"
#include "dppo/nav/follower.h"
#include "dppo/nav/planner.h"
#include "dppo/nav/route.h"

namespace dppo {

struct NavigationOptions {
  std::string checkpoint;
  std::vector<std::string> routes;    // route files
  std::vector<std::string> planners;  // planner specs; empty: fixed at the metric's sweep betas,
                                      // segments and critic
  int trials = 40;
  uint64_t seed = 1;
  double start_noise = 0.3;  // m (x and y) and rad / 3 (yaw) around the route's start
  FollowerConfig follower;
  bool stochastic = false;                   // SessionOptions::stochastic
  int threads = 1;                           // SessionOptions::threads
  CellProgress progress;                     // per route x planner
  std::vector<std::string> world_overrides;  // SessionOptions::world_overrides
};

// Where along the route a quantity was, averaged over the trials that got there.
struct RouteProfile {
  double bin = 0.5;                // m of progress per bin
  std::vector<double> beta, tail;  // mean per bin (NaN where no trial was)
  std::vector<int> samples;        // policy steps per bin
};

struct NavigationRow {
  std::string route, planner;
  int trials = 0;
  double reached = 0, fell = 0, stopped = 0;  // shares of the trials
  double mean_time = 0, time_sd = 0;          // s to the goal, over the trials that reached it
  double time_limit = 0;
  std::map<std::string, double> falls_at, stops_at;  // segment name -> share of the trials
  RouteProfile profile;
  std::vector<std::string> segment_names;
  std::vector<double> segment_ends;  // m along the route where each segment ends
};

std::vector<NavigationRow> navigation_experiment(const NavigationOptions& options);
std::string format_navigation(const std::vector<NavigationRow>& rows);
std::string navigation_json(const std::vector<NavigationRow>& rows, const std::string& checkpoint);

// The planners `navigate` runs by default for a policy of `metric`.
std::vector<std::string> default_planners(RiskMetric metric);

}  // namespace dppo
