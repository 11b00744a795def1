#include "dppo/play/route_driver.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include "dppo/checkpoint/checkpoint.h"
#include "dppo/tasks/locomotion/scenes.h"
#include "dppo/util/field.h"

namespace dppo {

namespace {

constexpr double kSceneMargin = 1.0;  // m a waypoint keeps from the scene's edge

Pose2 pose_of(const mjData* d) {
  const mjtNum* q = d->qpos;  // base position, then the quaternion w, x, y, z
  return {q[0], q[1],
          std::atan2(2 * (q[3] * q[6] + q[4] * q[5]), 1 - 2 * (q[5] * q[5] + q[6] * q[6]))};
}

void check_segment_betas(const Route& route, const TrainConfig& config, const std::string& path) {
  for (size_t k = 0; k < route.segments.size(); ++k) {
    const auto& beta = route.segments[k].beta;
    if (!beta) continue;
    try {
      check_policy_beta(config.risk.metric, config.risk.range(), *beta, false);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(path + ": key 'segment[" + std::to_string(k + 1) + "].beta': " + e.what());
    }
  }
}

}  // namespace

PreparedRoute prepare_route(const std::string& path, const TrainConfig& config, uint64_t seed) {
  PreparedRoute p;
  p.route = load_route(path);
  const PlayScene scene = [&] {
    try {
      return make_play_scene(p.route.scene, config.locomotion.terrain, seed);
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
  check_segment_betas(p.route, config, path);
  // a route that ends where it starts would be "reached" at its first step
  const Point2 end = p.route.segments.back().to;
  const double reach = FollowerConfig{}.reach;
  if (std::hypot(end.x - p.start.x, end.y - p.start.y) <= reach) {
    throw ConfigError(path + ": key 'segment[" + std::to_string(p.route.segments.size()) +
                      "].to': the last waypoint lies within " + std::to_string(reach).substr(0, 3) +
                      " m of the start (the follower's reach): the route would be reached at once");
  }
  p.time_limit = p.route.time_limit > 0 ? p.route.time_limit : default_time_limit(p.route, p.start);
  return p;
}

std::vector<SpawnPose> route_starts(const PreparedRoute& p, int robots, double noise,
                                    uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-noise, noise);
  std::vector<SpawnPose> offsets;
  for (int k = 0; k < robots; ++k) {
    offsets.push_back({p.start.x - p.scene_start.x + uniform(rng),
                       p.start.y - p.scene_start.y + uniform(rng), uniform(rng) / 3});
  }
  return offsets;
}

RouteDriver::RouteDriver(const PreparedRoute& route, const FollowerConfig& follower,
                         std::vector<PlannerSpec> planners, std::optional<PlannerSpec> toggle)
    : route_(route),
      follower_config_(follower),
      specs_(std::move(planners)),
      toggle_(std::move(toggle)),
      toggled_(specs_.size(), 0) {
  reset();
}

RouteDriver::~RouteDriver() = default;

void RouteDriver::reset() {
  followers_.assign(specs_.size(), WaypointFollower(route_.route, route_.start, follower_config_));
  planners_.resize(specs_.size());
  tails_.resize(specs_.size());
  for (int r = 0; r < robots(); ++r) restart(r);
}

void RouteDriver::restart(int robot) {
  followers_[robot] = WaypointFollower(route_.route, route_.start, follower_config_);
  planners_[robot] = make_planner(active_spec(robot));
  tails_[robot] = std::nan("");
}

const PlannerSpec& RouteDriver::active_spec(int robot) const {
  return toggled_[robot] && toggle_ ? *toggle_ : specs_[robot];
}

void RouteDriver::drive(int r, const PlaySession& session, TeleopState& state) {
  state.commands.resize(robots(), {0.0, 0.0, 0.0});
  const NavCommand c = followers_[r].command(pose_of(session.data(r)));
  state.commands[r] = {c.vx, c.vy, c.yaw_rate};
  if (followers_[r].done()) return;
  const auto quantiles = session.value_distribution(r, state.betas[r]).quantiles;
  const PlannerInput in{session.time(), followers_[r].progress(),
                        route_.route.segments[followers_[r].segment()].beta, &quantiles};
  state.betas[r] = planners_[r]->beta(in);
  tails_[r] = lower_tail(quantiles, kTraceAlpha);
}

std::string RouteDriver::explain(int robot) const {
  if (done(robot)) return active_spec(robot).name + ": at the goal";
  const std::string why = planners_[robot]->reason();
  return active_spec(robot).name + (why.empty() ? "" : ": " + why);
}

void RouteDriver::toggle_planner(int robot) {
  if (!toggle_) return;
  toggled_[robot] = !toggled_[robot];
  planners_[robot] = make_planner(active_spec(robot));
}

std::unique_ptr<RouteDriver> prepare_view_route(ViewOptions& view, double* time_limit) {
  if (view.route.empty()) {
    if (!view.planners.empty()) throw std::invalid_argument("--planner needs --route FILE");
    return nullptr;
  }
  const TrainConfig config = load_policy(view.session.checkpoint).config;
  const PreparedRoute route = prepare_route(view.route, config, view.session.seed);
  const auto parse = [&](const std::string& name) {
    return parse_planner(name, config.risk.metric, config.risk.range());
  };
  std::vector<PlannerSpec> planners;
  for (const auto& name : view.planners) planners.push_back(parse(name));
  if (planners.empty()) planners.push_back(parse("critic"));
  if (!view.betas.empty()) {
    throw std::invalid_argument("--betas and --route: on a route the planners set the betas");
  }
  view.betas.assign(planners.size(), neutral_beta(config.risk.metric));
  view.session.scene = route.route.scene;
  view.session.start_offsets = route_starts(route, static_cast<int>(planners.size()), 0.0, 0);
  if (time_limit) *time_limit = route.time_limit;
  return std::make_unique<RouteDriver>(route, FollowerConfig{}, std::move(planners),
                                       parse("critic"));
}

void drive_view(RouteDriver& driver, const PlaySession& session, std::vector<int>& falls_seen,
                TeleopState& state) {
  falls_seen.resize(driver.robots(), 0);
  state.notes.resize(driver.robots());
  for (int r = 0; r < driver.robots(); ++r) {
    if (session.fallen(r)) continue;  // it lies until the session restarts it
    if (session.falls(r) > falls_seen[r]) falls_seen[r] = session.falls(r), driver.restart(r);
    driver.drive(r, session, state);
    state.notes[r] = driver.explain(r);
  }
}

}  // namespace dppo
