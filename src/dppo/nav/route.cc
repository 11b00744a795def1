#include "dppo/nav/route.h"

#include <toml++/toml.h>

#include <cmath>
#include <cstdio>

#include "dppo/config/toml_guard.h"
#include "dppo/util/field.h"
#include "dppo/util/files.h"

namespace dppo {

namespace {

constexpr double kMaxSpeed = 2.0;  // m/s: beyond anything the policies are trained for

struct Reader {
  const std::string& source;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ConfigError(source + ": key '" + key + "': " + what);
  }
  double number(const toml::node& node, const std::string& key) const {
    if (auto v = node.value<double>(); v && std::isfinite(*v)) return *v;
    fail(key, "expected a number");
  }
  Point2 point(const toml::node& node, const std::string& key) const {
    const auto* list = node.as_array();
    if (!list || list->size() != 2) fail(key, "expected [x, y] in m");
    return {number(*list->get(0), key), number(*list->get(1), key)};
  }
  double speed(const toml::node& node, const std::string& key) const {
    const double v = number(node, key);
    if (!(v > 0 && v <= kMaxSpeed)) fail(key, "expected a speed in (0, 2] m/s");
    return v;
  }
};

RouteSegment parse_segment(const Reader& in, const toml::table& table, int index,
                           double default_speed) {
  const std::string prefix = "segment[" + std::to_string(index + 1) + "].";
  RouteSegment segment;
  segment.speed = default_speed;
  segment.name = "segment " + std::to_string(index + 1);
  bool has_to = false;
  for (const auto& [key_view, node] : table) {
    const std::string key(key_view.str()), where = prefix + key;
    if (key == "name") {
      auto name = node.value<std::string>();
      if (!name || name->empty()) in.fail(where, "expected a non-empty string");
      segment.name = *name;
    } else if (key == "to") {
      segment.to = in.point(node, where), has_to = true;
    } else if (key == "speed") {
      segment.speed = in.speed(node, where);
    } else if (key == "beta") {
      segment.beta = in.number(node, where);
    } else {
      in.fail(where, "unknown key (expected name, to, speed, beta)");
    }
  }
  if (!has_to) in.fail(prefix + "to", "missing (the waypoint [x, y] the segment ends at)");
  return segment;
}

}  // namespace

std::vector<double> Route::segment_ends(const Point2& from) const {
  std::vector<double> ends;
  Point2 at = from;
  for (const auto& s : segments) {
    ends.push_back((ends.empty() ? 0.0 : ends.back()) + std::hypot(s.to.x - at.x, s.to.y - at.y));
    at = s.to;
  }
  return ends;
}

Route parse_route(const std::string& text, const std::string& source) {
  const toml::table root = parse_toml(text, source);
  const Reader in{source};
  Route route;
  route.source = source;
  double speed = 1.0;
  const toml::array* segments = nullptr;
  for (const auto& [key_view, node] : root) {
    const std::string key(key_view.str());
    if (key == "scene") {
      auto scene = node.value<std::string>();
      if (!scene) in.fail(key, "expected a scene name (e.g. \"course\", \"flat\")");
      route.scene = *scene;
    } else if (key == "start") {
      route.start = in.point(node, key);
    } else if (key == "speed") {
      speed = in.speed(node, key);
    } else if (key == "time_limit") {
      route.time_limit = in.number(node, key);
      if (!(route.time_limit > 0 && route.time_limit <= 3600)) {
        in.fail(key, "expected seconds in (0, 3600]");
      }
    } else if (key == "segment") {
      segments = node.as_array();
      if (!segments || !segments->is_array_of_tables()) in.fail(key, "expected [[segment]] tables");
    } else {
      in.fail(key, "unknown key (expected scene, start, speed, time_limit, [[segment]])");
    }
  }
  if (!segments || segments->empty()) {
    in.fail("segment", "missing: a route needs at least one [[segment]] with a waypoint 'to'");
  }
  for (size_t k = 0; k < segments->size(); ++k) {
    route.segments.push_back(
        parse_segment(in, *segments->get(k)->as_table(), static_cast<int>(k), speed));
  }
  return route;
}

Route load_route(const std::string& path) {
  return parse_route(read_regular_file(path, kMaxConfigBytes), path);
}

void check_route_extent(const Route& route, const Point2& start, double x0, double x1, double y0,
                        double y1) {
  const auto inside = [&](const Point2& p) {
    return p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1;
  };
  char box[128];
  std::snprintf(box, sizeof box, "[%.2f, %.2f] x [%.2f, %.2f] m", x0, x1, y0, y1);
  if (!inside(start)) {
    throw ConfigError(route.source + ": key 'start': outside the scene '" + route.scene + "' (" +
                      box + ")");
  }
  Point2 at = start;
  for (size_t k = 0; k < route.segments.size(); ++k) {
    const auto& s = route.segments[k];
    const std::string key = "segment[" + std::to_string(k + 1) + "].to";
    if (!inside(s.to)) {
      throw ConfigError(route.source + ": key '" + key + "': the waypoint leaves the scene '" +
                        route.scene + "' (" + box + ")");
    }
    if (std::hypot(s.to.x - at.x, s.to.y - at.y) < 0.05) {
      throw ConfigError(route.source + ": key '" + key +
                        "': the waypoint repeats the one before it (segments need a length)");
    }
    at = s.to;
  }
}

double default_time_limit(const Route& route, const Point2& start) {
  const auto ends = route.segment_ends(start);
  double seconds = 0;
  for (size_t k = 0; k < ends.size(); ++k) {
    seconds += (ends[k] - (k ? ends[k - 1] : 0.0)) / route.segments[k].speed;
  }
  return 2 * seconds + 10.0;
}

}  // namespace dppo
