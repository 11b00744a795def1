// Planners that set a robot's beta along a route, once per policy step:
//   fixed:BETA   one beta throughout (the baseline)
//   segments     the route file's beta of the segment being followed (an operator's plan);
//                segments without one run the neutral beta
//   critic       from the distributional critic at the robot's state: caution when the predicted
//                lower tail is low, commitment when caution stalls (CriticRule below)
// A planner holds one robot's state (the critic's hysteresis): make one per robot.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dppo/risk/distortion.h"

namespace dppo {

struct PlannerInput {
  double time = 0;                     // s since the trial began
  double progress = 0;                 // m along the route (the follower's)
  std::optional<double> segment_beta;  // the route's beta for the current segment
  // the critic's quantiles at the robot's state (ascending; one value for an expected-value
  // critic), read with the beta the robot ran the last step
  const std::vector<double>* quantiles = nullptr;
};

// The critic planner's rule. tail = CVaR_alpha of the critic's quantiles (the mean of the lowest
// alpha share of predicted returns). The robot runs `seeking` (fast, the paper's choice where
// nothing threatens) while tail >= threshold; below it, `averse` (caution: the paper's averse
// robot descends the stairs safely and refuses what it would likely fail); back to seeking once
// tail > threshold + hysteresis. A cautious robot that has gained less than `stall_distance` m
// along the route for `stall_time` s is refusing: it commits (runs `seeking`, the setting that
// tries, for `commit_time` s) so that a route with only one way through is still attempted. The
// threshold is in the policy's return units: the default lies between the shipped policy's tail
// on open ground (2.7-2.9) and 0.5 m before the course's stairs (2.0) and barrier (0.9), from
// its profile along the course's routes (docs/experiments/navigation.md).
struct CriticRule {
  double alpha = 0.1;
  double threshold = 2.3;
  double hysteresis = 0.3;
  double seeking = -1.5, averse = 1.5;
  double stall_time = 3.0, stall_distance = 0.3, commit_time = 5.0;
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual double beta(const PlannerInput& in) = 0;
  // why the last beta (e.g. "tail 1.21 < 1.50: cautious"), for the viewer's overlay
  virtual std::string reason() const { return ""; }
};

struct PlannerSpec {
  std::string name;  // as given: fixed:1.5, segments, critic[:key=value,...]
  enum class Kind { kFixed, kSegments, kCritic } kind = Kind::kFixed;
  double beta = 0;  // fixed: the beta; segments: the beta of segments without one
  CriticRule rule;
};

// Parses "fixed:BETA", "segments" or "critic" with optional ":key=value,key=value" overrides
// of CriticRule's fields (alpha, threshold, hysteresis, seeking, averse, stall_time,
// stall_distance, commit_time). Every beta is checked against the policy's range; throws
// std::invalid_argument naming the spec and what was expected.
PlannerSpec parse_planner(const std::string& spec, RiskMetric metric, BetaRange trained);

std::unique_ptr<Planner> make_planner(const PlannerSpec& spec);

// CVaR_alpha of ascending quantiles: the mean of the lowest ceil(alpha n) of them.
double lower_tail(const std::vector<double>& quantiles, double alpha);

}  // namespace dppo
