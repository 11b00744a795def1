// A route for the locomotion policy: 2-D waypoints on a play scene, a speed per segment and,
// optionally, the beta an operator plans for it. A TOML file, validated as configs are (errors
// name the file and the key):
//
//   scene = "course"           # a play scene (tasks/locomotion/scenes.h)
//   start = [1.5, 0.0]         # m; robots start here (default: the scene's start), facing +x
//   speed = 1.0                # m/s, the segments' default
//   time_limit = 40.0          # s a trial may take (default: twice the length at the speeds + 10
//   s)
//   [[segment]]
//   name = "stairs"            # what the segment crosses: refusals and falls are counted by it
//   to = [5.0, 0.0]            # m, the waypoint it ends at
//   speed = 0.8                # m/s (optional)
//   beta = 1.5                 # the operator's beta for it (optional; the `segments` planner)
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace dppo {

struct Point2 {
  double x = 0, y = 0;
};

struct RouteSegment {
  std::string name;
  Point2 to;
  double speed = 1.0;          // m/s
  std::optional<double> beta;  // the operator's plan
};

struct Route {
  std::string source;  // file name, for messages
  std::string scene = "flat";
  std::optional<Point2> start;  // none: the scene's start
  double time_limit = 0;        // s; 0: derived (default_time_limit)
  std::vector<RouteSegment> segments;

  // m along the route from `from` to the end of each segment
  std::vector<double> segment_ends(const Point2& from) const;
};

// Throw dppo::ConfigError naming the source and the key.
Route parse_route(const std::string& text, const std::string& source);
Route load_route(const std::string& path);  // a regular file of at most 1 MB

// Every waypoint (and the start) inside [x0, x1] x [y0, y1] (the scene's terrain less a margin);
// throws ConfigError naming the segment.
void check_route_extent(const Route& route, const Point2& start, double x0, double x1, double y0,
                        double y1);

// Twice the time the route takes at its speeds, plus 10 s (turns, slow steps).
double default_time_limit(const Route& route, const Point2& start);

}  // namespace dppo
