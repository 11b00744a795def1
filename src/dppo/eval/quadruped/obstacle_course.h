// The paper's obstacle course (its Figure 6) as a measured protocol: for each route and beta,
// robots sent along the route under a straight forward command, counted as refusals, failures and
// successes (trials.h). The routes are the course scene's sections (scenes.h):
//   stairs_down  three 25 cm steps down from the start platform        (route b)
//   barrier      over the 55 cm barrier, which spans |y| < 2 m          (route c)
//   ramp         up the 12 degree ramp to its platform                  (route a)
//   pit          down the 85 cm drop into the pit                        (route e)
// The paper: the risk-seeking policy tries the barrier and the pit and often falls, and walks
// faster; the risk-averse one descends the stairs safely and refuses the barrier and the pit.
#pragma once

#include <string>
#include <vector>

#include "dppo/eval/quadruped/trials.h"

namespace dppo {

struct CourseRoute {
  std::string name;
  double start_x;     // m, the base's start on the course (robots up to 0.5 m behind it)
  double edge_x;      // m, where the obstacle begins
  double goal_x;      // m, the base past it: across
  bool climb;         // up (barrier, ramp) or down (stairs, pit)
  double half_width;  // m, the obstacle's extent in |y| (crossing outside it is going around)
  double top_height;  // m above the approach: a foot this high at the edge engages a climb
};

const std::vector<CourseRoute>& course_routes();
const CourseRoute& course_route(const std::string& name);  // throws naming the routes

struct CourseOptions : TrialOptions {
  std::vector<std::string> routes;  // empty: all
};

struct CourseRow {
  std::string route;
  double beta = 0;
  double duration = 0;  // s each trial lasted: twice the route's length at the command, plus 3 s
  TrialOutcomes outcomes;
};

// Judges one robot on a route after a policy step (the watcher of run_trials).
void judge_course_trial(const CourseRoute& route, const RobotView& robot, TrialRecord& record);

std::vector<CourseRow> course_experiment(const CourseOptions& options);
std::string format_course(const std::vector<CourseRow>& rows);
std::string course_json(const std::vector<CourseRow>& rows);

}  // namespace dppo
