#include "dppo/eval/navigation.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>

#include "dppo/config/field.h"
#include "dppo/eval/play_session.h"
#include "dppo/runner/checkpoint.h"
#include "dppo/tasks/locomotion/scenes.h"
#include "dppo/util/json.h"

namespace dppo {

namespace {

constexpr double kSceneMargin = 1.0;  // m a waypoint keeps from the scene's edge
constexpr double kTraceAlpha = 0.1;   // the lower tail the profile records, for every planner

// A route with what running it needs: where it starts and how long it may take.
struct PreparedRoute {
  Route route;
  Point2 start;
  SpawnPose scene_start;  // where the scene puts robots: their start offsets are from it
  double time_limit = 0;
};

Pose2 pose_of(const mjData* d) {
  const mjtNum* q = d->qpos;  // base position, then the quaternion w, x, y, z
  return {q[0], q[1],
          std::atan2(2 * (q[3] * q[6] + q[4] * q[5]), 1 - 2 * (q[5] * q[5] + q[6] * q[6]))};
}

// Loads and checks every route against the policy before anything is simulated.
std::vector<PreparedRoute> prepare_routes(const NavigationOptions& options,
                                          const TrainConfig& config) {
  std::vector<PreparedRoute> prepared;
  for (const auto& path : options.routes) {
    PreparedRoute p;
    p.route = load_route(path);
    const PlayScene scene = [&] {
      try {
        return make_play_scene(p.route.scene, config.locomotion.terrain, options.seed);
      } catch (const std::invalid_argument& e) {
        throw ConfigError(path + ": key 'scene': " + e.what());
      }
    }();
    p.scene_start = scene.start;
    p.start = p.route.start.value_or(Point2{scene.start.x, scene.start.y});
    double x0 = -1e3, x1 = 1e3, y0 = -1e3, y1 = 1e3;  // a plane has no edge
    if (scene.terrain) {
      const HeightField& f = scene.terrain->field;
      x0 = f.x0 + kSceneMargin, x1 = f.x0 + (f.nx - 1) * f.resolution - kSceneMargin;
      y0 = f.y0 + kSceneMargin, y1 = f.y0 + (f.ny - 1) * f.resolution - kSceneMargin;
    }
    check_route_extent(p.route, p.start, x0, x1, y0, y1);
    for (size_t k = 0; k < p.route.segments.size(); ++k) {
      const auto& beta = p.route.segments[k].beta;
      if (!beta) continue;
      try {
        check_policy_beta(config.risk.metric, config.risk.range(), *beta, false);
      } catch (const std::invalid_argument& e) {
        throw ConfigError(path + ": key 'segment[" + std::to_string(k + 1) +
                          "].beta': " + e.what());
      }
    }
    p.time_limit =
        p.route.time_limit > 0 ? p.route.time_limit : default_time_limit(p.route, p.start);
    prepared.push_back(std::move(p));
  }
  if (prepared.empty()) throw std::invalid_argument("navigate: no route given (--route FILE)");
  return prepared;
}

std::vector<SpawnPose> noisy_starts(const PreparedRoute& p, const NavigationOptions& options) {
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> noise(-options.start_noise, options.start_noise);
  std::vector<SpawnPose> offsets;
  for (int k = 0; k < options.trials; ++k) {
    offsets.push_back({p.start.x - p.scene_start.x + noise(rng),
                       p.start.y - p.scene_start.y + noise(rng), noise(rng) / 3});
  }
  return offsets;
}

struct TrialState {
  bool active = true, reached = false, fell = false;
  double time = 0;
};

void add_to_profile(RouteProfile& profile, double progress, double beta, double tail) {
  const size_t bin = static_cast<size_t>(std::max(0.0, progress) / profile.bin);
  if (bin >= profile.samples.size()) {
    profile.samples.resize(bin + 1, 0);
    profile.beta.resize(bin + 1, 0.0);
    profile.tail.resize(bin + 1, 0.0);
  }
  ++profile.samples[bin];
  profile.beta[bin] += beta;
  profile.tail[bin] += tail;
}

NavigationRow summarise(const PreparedRoute& p, const std::string& planner,
                        const std::vector<TrialState>& trials,
                        const std::vector<WaypointFollower>& followers, RouteProfile profile) {
  NavigationRow row;
  row.route = p.route.source, row.planner = planner;
  row.trials = static_cast<int>(trials.size());
  row.time_limit = p.time_limit;
  double sum = 0, squares = 0;
  const double share = 1.0 / row.trials;
  for (size_t r = 0; r < trials.size(); ++r) {
    const auto& t = trials[r];
    const std::string& where = p.route.segments[followers[r].segment()].name;
    if (t.reached) {
      row.reached += share, sum += t.time, squares += t.time * t.time;
    } else if (t.fell) {
      row.fell += share, row.falls_at[where] += share;
    } else {
      row.stopped += share, row.stops_at[where] += share;
    }
  }
  const double n = row.reached * row.trials;
  if (n > 0) {
    row.mean_time = sum / n;
    row.time_sd = std::sqrt(std::max(0.0, squares / n - row.mean_time * row.mean_time));
  }
  for (size_t b = 0; b < profile.samples.size(); ++b) {
    const double count = profile.samples[b];
    profile.beta[b] = count ? profile.beta[b] / count : std::nan("");
    profile.tail[b] = count ? profile.tail[b] / count : std::nan("");
  }
  row.profile = std::move(profile);
  for (const auto& segment : p.route.segments) row.segment_names.push_back(segment.name);
  row.segment_ends = p.route.segment_ends(p.start);
  return row;
}

NavigationRow run_cell(const NavigationOptions& options, const PreparedRoute& p,
                       const PlannerSpec& spec) {
  SessionOptions session_options;
  session_options.checkpoint = options.checkpoint;
  session_options.scene = p.route.scene;
  session_options.seed = options.seed;
  session_options.world_overrides = options.world_overrides;
  session_options.stochastic = options.stochastic;
  session_options.threads = options.threads;
  session_options.fallen_hold = 2 * p.time_limit;  // the fallen stay down
  session_options.start_offsets = noisy_starts(p, options);
  PlaySession session(session_options);
  const int n = session.robots();
  std::vector<WaypointFollower> followers(n, WaypointFollower(p.route, p.start, options.follower));
  std::vector<std::unique_ptr<Planner>> planners;
  for (int r = 0; r < n; ++r) planners.push_back(make_planner(spec));
  std::vector<TrialState> trials(n);
  TeleopState state;
  state.betas.assign(n, neutral_beta(session.info().metric));
  state.commands.assign(n, {0.0, 0.0, 0.0});
  RouteProfile profile;
  for (int active = n; active > 0 && session.time() < p.time_limit;) {
    for (int r = 0; r < n; ++r) {
      if (!trials[r].active) continue;
      const NavCommand c = followers[r].command(pose_of(session.data(r)));
      state.commands[r] = {c.vx, c.vy, c.yaw_rate};
      if (followers[r].done()) {
        trials[r] = {false, true, false, session.time()};
        --active;
        continue;
      }
      const auto quantiles = session.value_distribution(r, state.betas[r]).quantiles;
      const PlannerInput in{session.time(), followers[r].progress(),
                            p.route.segments[followers[r].segment()].beta, &quantiles};
      state.betas[r] = planners[r]->beta(in);
      add_to_profile(profile, in.progress, state.betas[r], lower_tail(quantiles, kTraceAlpha));
    }
    session.step(state);
    for (int r = 0; r < n; ++r) {
      if (trials[r].active && session.fallen(r))
        trials[r] = {false, false, true, session.time()}, --active;
    }
  }
  return summarise(p, spec.name, trials, followers, std::move(profile));
}

}  // namespace

std::vector<std::string> default_planners(RiskMetric metric) {
  std::vector<std::string> planners;
  for (double beta : risk_metric_info(metric).sweep_betas) {
    char spec[32];
    std::snprintf(spec, sizeof spec, "fixed:%g", beta);
    planners.push_back(spec);
  }
  planners.push_back("segments");
  planners.push_back("critic");
  return planners;
}

std::vector<NavigationRow> navigation_experiment(const NavigationOptions& options) {
  if (options.trials <= 0) throw std::invalid_argument("navigate: --trials must be > 0");
  const TrainConfig config = load_policy(options.checkpoint).config;
  const auto routes = prepare_routes(options, config);
  std::vector<PlannerSpec> specs;
  for (const auto& name :
       options.planners.empty() ? default_planners(config.risk.metric) : options.planners) {
    specs.push_back(parse_planner(name, config.risk.metric, config.risk.range()));
  }
  const int total = static_cast<int>(routes.size() * specs.size());
  std::vector<NavigationRow> rows;
  for (const auto& route : routes) {
    for (const auto& spec : specs) {
      if (options.progress.stopped()) return rows;
      rows.push_back(run_cell(options, route, spec));
      options.progress.done(static_cast<int>(rows.size()), total);
    }
  }
  return rows;
}

std::string format_navigation(const std::vector<NavigationRow>& rows) {
  std::ostringstream out;
  out << "route                      planner            trials reached  +-se    fell stopped  "
         "time s  +-sd  where it failed\n";
  char line[192];
  for (const auto& r : rows) {
    const double se = std::sqrt(r.reached * (1 - r.reached) / r.trials);
    std::snprintf(line, sizeof line, "%-26s %-18s %6d %7.3f %5.3f %7.3f %7.3f %7.2f %5.2f  ",
                  r.route.c_str(), r.planner.c_str(), r.trials, r.reached, se, r.fell, r.stopped,
                  r.mean_time, r.time_sd);
    out << line;
    for (const auto& [name, share] : r.falls_at) out << "fell@" << name << " " << share << " ";
    for (const auto& [name, share] : r.stops_at) out << "stopped@" << name << " " << share << " ";
    out << "\n";
  }
  return out.str();
}

std::string navigation_json(const std::vector<NavigationRow>& rows, const std::string& checkpoint) {
  Json all = Json::array();
  const auto finite_or_null = [](const std::vector<double>& values) {
    Json list = Json::array();
    for (double v : values) list.push_back(std::isfinite(v) ? Json(v) : Json(nullptr));
    return list;
  };
  for (const auto& r : rows) {
    all.push_back({{"route", r.route},
                   {"planner", r.planner},
                   {"trials", r.trials},
                   {"reached", r.reached},
                   {"reached_se", std::sqrt(r.reached * (1 - r.reached) / r.trials)},
                   {"fell", r.fell},
                   {"stopped", r.stopped},
                   {"mean_time_s", r.mean_time},
                   {"time_sd_s", r.time_sd},
                   {"time_limit_s", r.time_limit},
                   {"falls_at", r.falls_at},
                   {"stops_at", r.stops_at},
                   {"segments", r.segment_names},
                   {"segment_ends_m", r.segment_ends},
                   {"profile",
                    {{"bin_m", r.profile.bin},
                     {"beta", finite_or_null(r.profile.beta)},
                     {"tail_cvar", kTraceAlpha},
                     {"tail", finite_or_null(r.profile.tail)},
                     {"samples", r.profile.samples}}}});
  }
  return json_text(Json{{"checkpoint", checkpoint}, {"rows", all}});
}

}  // namespace dppo
