#include "dppo/eval/quadruped/obstacle_course.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "dppo/tasks/locomotion/scenes.h"
#include "dppo/util/json.h"

namespace dppo {

namespace {

constexpr double kAnywhere = 5.0;  // half the course's width: no way around

}  // namespace

const std::vector<CourseRoute>& course_routes() {
  using L = CourseLayout;
  static const std::vector<CourseRoute> routes = {
      {"stairs_down", 1.8, L::kStairsStart, L::kStairsEnd + 0.5, false, kAnywhere, 0.0},
      {"barrier", 6.5, L::kBarrierStart, L::kBarrierEnd + 0.6, true, L::kBarrierHalfWidth,
       L::kBarrierHeight},
      {"ramp", 9.5, L::kRampStart, L::kRampEnd + 0.5, true, kAnywhere, 0.0},
      {"pit", 15.5, L::kPitStart, L::kPitStart + 1.0, false, kAnywhere, 0.0},
  };
  return routes;
}

const CourseRoute& course_route(const std::string& name) {
  std::string names;
  for (const auto& route : course_routes()) {
    if (route.name == name) return route;
    names += (names.empty() ? "" : ", ") + route.name;
  }
  throw std::invalid_argument("unknown course route '" + name + "': expected one of " + names);
}

void judge_course_trial(const CourseRoute& route, const RobotView& robot, TrialRecord& record) {
  for (int foot : robot.feet) {
    const mjtNum* p = robot.data->geom_xpos + 3 * foot;
    if (route.climb) {  // a foot beyond the edge, or raised half the obstacle's height before it
      record.tried |=
          p[0] > route.edge_x || (p[0] > route.edge_x - 0.1 && p[2] > 0.5 * route.top_height);
    } else {  // a foot over the drop
      record.tried |= p[0] > route.edge_x + 0.02;
    }
  }
  // across, and over the obstacle rather than around it
  const mjtNum* base = robot.data->qpos;
  record.succeeded = base[0] > route.goal_x && std::abs(base[1]) < route.half_width;
}

namespace {

CourseRow run_route(const CourseOptions& options, const CourseRoute& route, double beta) {
  const double across = std::min(3.0, route.half_width - 0.5);
  auto offsets = spread_starts(options.trials, 0.5, across, options.seed);
  for (auto& o : offsets) o.x += route.start_x - CourseLayout::kStartX;
  const double length = route.goal_x - route.start_x + 0.5;
  const double edge = route.edge_x - CourseLayout::kStartX;  // past the scene's start
  TrialSetup setup = trial_setup(options, beta);
  setup.scene = "course";
  setup.offsets = offsets;
  setup.duration = 2 * length / std::abs(options.speed) + 3.0;
  setup.approach_x = edge - kApproachDistance;
  setup.probes = {{"1.0 m before", edge - 1.0}, {"0.5 m before", edge - 0.5}, {"edge", edge}};
  const auto records = run_trials(setup, [&](const RobotView& robot, TrialRecord& record) {
    judge_course_trial(route, robot, record);
  });
  return {route.name, beta, setup.duration, tally(records)};
}

}  // namespace

std::vector<CourseRow> course_experiment(const CourseOptions& options) {
  if (options.speed <= 0) throw std::invalid_argument("course: --speed must be > 0 m/s");
  std::vector<const CourseRoute*> routes;
  for (const auto& name : options.routes) routes.push_back(&course_route(name));
  if (routes.empty()) {
    for (const auto& route : course_routes()) routes.push_back(&route);
  }
  return run_trial_cells<CourseRow>(options, routes, [&](const CourseRoute* route, double beta) {
    return run_route(options, *route, beta);
  });
}

std::string format_course(const std::vector<CourseRow>& rows) {
  std::ostringstream out;
  out << "route          beta " << outcome_columns_header() << "  time s\n";
  char line[64];
  for (const auto& r : rows) {
    std::snprintf(line, sizeof line, "%-12s %6.2f ", r.route.c_str(), r.beta);
    out << line << outcome_columns(r.outcomes);
    std::snprintf(line, sizeof line, " %7.2f\n", r.outcomes.mean_success_time);
    out << line;
  }
  return out.str();
}

std::string course_json(const std::vector<CourseRow>& rows) {
  std::vector<std::pair<std::string, const TrialOutcomes*>> cells;
  for (const auto& r : rows) cells.emplace_back(r.route, &r.outcomes);
  const auto pooled = pooled_probes(cells);  // over the betas of each route
  Json all = Json::array();
  for (size_t k = 0; k < rows.size(); ++k) {
    const auto& r = rows[k];
    Json row = {{"route", r.route}, {"beta", r.beta}, {"duration_s", r.duration}};
    add_outcome_json(r.outcomes, row, pooled[k]);
    all.push_back(row);
  }
  return json_text(all);
}

}  // namespace dppo
