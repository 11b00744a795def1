#include "dppo/play/timeline.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dppo/config/config_file.h"
#include "dppo/config/toml_guard.h"
#include "dppo/util/files.h"

namespace dppo {

namespace {

std::string where(const Timeline& t, int event, const std::string& key) {
  return t.source + ": [[event]] number " + std::to_string(event + 1) + ", key '" + key + "': ";
}

double number(const toml::node& node, const std::string& prefix) {
  if (auto v = node.value<double>()) return *v;  // integers convert too
  throw ConfigError(prefix + "expected a number");
}

std::vector<double> betas_of(const toml::node& node, const std::string& prefix) {
  if (const auto* list = node.as_array()) {
    std::vector<double> betas;
    for (const auto& item : *list) betas.push_back(number(item, prefix));
    if (betas.empty()) throw ConfigError(prefix + "expected at least one beta");
    return betas;
  }
  return {number(node, prefix)};
}

TimelineEvent parse_event(const Timeline& timeline, const toml::table& table, int index) {
  TimelineEvent event;
  bool has_t = false;
  for (const auto& [key_view, node] : table) {
    const std::string key(key_view.str());
    const std::string prefix = where(timeline, index, key);
    if (key == "t") {
      event.t = number(node, prefix), has_t = true;
    } else if (key == "vx") {
      event.vx = number(node, prefix);
    } else if (key == "vy") {
      event.vy = number(node, prefix);
    } else if (key == "yaw_rate") {
      event.yaw_rate = number(node, prefix);
    } else if (key == "beta") {
      event.betas = betas_of(node, prefix);
    } else if (key == "reset") {
      auto flag = node.value<bool>();
      if (!flag) throw ConfigError(prefix + "expected true or false");
      event.reset = *flag;
    } else {
      throw ConfigError(prefix + "unknown key (expected t, vx, vy, yaw_rate, beta, reset)");
    }
  }
  if (!has_t) throw ConfigError(where(timeline, index, "t") + "missing (the time in s)");
  if (event.t < 0 || event.t > timeline.duration) {
    throw ConfigError(where(timeline, index, "t") + "expected a time in [0, duration]");
  }
  return event;
}

}  // namespace

Timeline parse_timeline(const std::string& text, const std::string& source) {
  const toml::table root = parse_toml(text, source);
  Timeline timeline;
  timeline.source = source;
  for (const auto& [key, node] : root) {
    if (key != "duration" && key != "event") {
      throw ConfigError(source + ": key '" + std::string(key.str()) +
                        "': unknown key (expected duration and [[event]] tables)");
    }
  }
  const auto* duration = root.get("duration");
  if (!duration) throw ConfigError(source + ": key 'duration': missing (seconds of video)");
  timeline.duration = number(*duration, source + ": key 'duration': ");
  if (!(timeline.duration > 0 && timeline.duration <= 3600)) {
    throw ConfigError(source + ": key 'duration': expected a number of seconds in (0, 3600]");
  }
  if (const auto* events = root.get("event")) {
    const auto* list = events->as_array();
    if (!list || !list->is_array_of_tables()) {
      throw ConfigError(source + ": key 'event': expected [[event]] tables");
    }
    for (size_t k = 0; k < list->size(); ++k) {
      timeline.events.push_back(
          parse_event(timeline, *list->get(k)->as_table(), static_cast<int>(k)));
    }
  }
  std::stable_sort(timeline.events.begin(), timeline.events.end(),
                   [](const auto& a, const auto& b) { return a.t < b.t; });
  return timeline;
}

Timeline load_timeline(const std::string& path) {
  return parse_timeline(read_regular_file(path, kMaxConfigBytes), path);
}

void check_timeline(const Timeline& timeline, int robots, const TeleopLimits& limits) {
  for (size_t k = 0; k < timeline.events.size(); ++k) {
    const auto& e = timeline.events[k];
    const auto fail = [&](const std::string& key, const std::string& what) {
      throw ConfigError(where(timeline, static_cast<int>(k), key) + what);
    };
    if (e.betas.size() > 1 && static_cast<int>(e.betas.size()) != robots) {
      fail("beta", "a list needs one beta per robot (" + std::to_string(robots) + ")");
    }
    for (double b : e.betas) {
      if (b < limits.beta.min || b > limits.beta.max) {
        std::ostringstream range;
        range << "beta " << b << " is outside the policy's range [" << limits.beta.min << ", "
              << limits.beta.max << "]";
        fail("beta", range.str());
      }
    }
    if (e.vx && std::abs(*e.vx) > limits.max_vx) fail("vx", "beyond the speed limit");
    if (e.vy && std::abs(*e.vy) > limits.max_vy) fail("vy", "beyond the speed limit");
    if (e.yaw_rate && std::abs(*e.yaw_rate) > limits.max_yaw_rate) {
      fail("yaw_rate", "beyond the turn-rate limit");
    }
  }
}

TeleopState apply_events(const Timeline& timeline, double from, double to, TeleopState s) {
  for (const auto& e : timeline.events) {
    if (e.t < from || e.t >= to) continue;
    if (e.vx) s.vx = *e.vx;
    if (e.vy) s.vy = *e.vy;
    if (e.yaw_rate) s.yaw_rate = *e.yaw_rate;
    for (size_t r = 0; r < s.betas.size() && !e.betas.empty(); ++r) {
      s.betas[r] = e.betas.size() == 1 ? e.betas[0] : e.betas[r];
    }
    if (e.reset) s.reset_requested = true;
  }
  return s;
}

}  // namespace dppo
