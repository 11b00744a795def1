// Risk-aware navigation: the waypoint follower's geometry, route files, the planners' choices on
// hand-made critic outputs, and `navigate`'s protocol on a real (untrained) policy.
#include "dppo/eval/navigation.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "dppo/play/route_driver.h"
#include "dppo/tasks/locomotion/scenes.h"
#include "dppo/util/field.h"
#include "support/test_policies.h"

namespace dppo {
namespace {

Route route_of(std::vector<Point2> waypoints, double speed = 1.0) {
  Route route;
  route.source = "test";
  for (const auto& p : waypoints) route.segments.push_back({"s", p, speed, std::nullopt});
  return route;
}

double distance_to(const Point2& a, const Point2& b, const Pose2& p) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double t =
      std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
  return std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy);
}

TEST(WaypointFollower, CommandsFollowThePurePursuitGeometry) {
  const Route route = route_of({{10, 0}}, 0.8);
  FollowerConfig config;
  WaypointFollower aligned(route, {0, 0}, config);
  const NavCommand straight = aligned.command({2, 0, 0});
  EXPECT_NEAR(straight.vx, 0.8, 1e-12);
  EXPECT_NEAR(straight.yaw_rate, 0.0, 1e-12);
  EXPECT_EQ(straight.vy, 0.0);
  EXPECT_NEAR(aligned.progress(), 2.0, 1e-12);
  // 0.3 m to the left of the line, facing along it: the target lies `lookahead` ahead on the line
  WaypointFollower offset(route, {0, 0}, config);
  const NavCommand c = offset.command({2, 0.3, 0});
  const double error = std::atan2(-0.3, config.lookahead);
  EXPECT_NEAR(c.yaw_rate, config.yaw_gain * error, 1e-12);
  EXPECT_NEAR(c.vx, 0.8 * std::cos(error), 1e-12);
  // facing away from the target: turn on the spot at the limit
  WaypointFollower backwards(route, {0, 0}, config);
  const NavCommand turn = backwards.command({2, 0, 0.9 * std::numbers::pi});
  EXPECT_EQ(turn.vx, 0.0);
  EXPECT_NEAR(std::abs(turn.yaw_rate), config.max_yaw_rate, 1e-12);
}

TEST(WaypointFollower, AUnicycleReachesEveryWaypointOfAnLShapedRoute) {
  const Route route = route_of({{4, 0}, {4, 3}, {0, 3}});
  WaypointFollower follower(route, {0, 0});
  Pose2 pose{0, -0.2, 0.3};  // off the line and turned, as a noisy start
  const double dt = 0.02;
  double worst = 0, t = 0;
  bool corner_passed = false;
  for (; t < 30 && !follower.done(); t += dt) {
    const NavCommand c = follower.command(pose);
    pose.yaw += c.yaw_rate * dt;
    pose.x += c.vx * std::cos(pose.yaw) * dt;
    pose.y += c.vx * std::sin(pose.yaw) * dt;
    double nearest = 1e9;  // distance to the route's polyline
    const Point2 corners[] = {{0, 0}, {4, 0}, {4, 3}, {0, 3}};
    for (int k = 0; k < 3; ++k)
      nearest = std::min(nearest, distance_to(corners[k], corners[k + 1], pose));
    worst = std::max(worst, t > 2 ? nearest : 0.0);
    corner_passed |= std::hypot(pose.x - 4, pose.y - 3) < 0.6;
  }
  EXPECT_TRUE(follower.done()) << "not at the goal after " << t << " s";
  EXPECT_LT(std::hypot(pose.x, pose.y - 3), FollowerConfig{}.reach + 0.05);
  EXPECT_TRUE(corner_passed);
  EXPECT_LT(worst, 0.5) << "cut a corner by more than the lookahead allows";
  EXPECT_LT(t, 13.0);  // 11 m at 1 m/s, less the last 0.4, plus the corners
  EXPECT_GT(follower.progress(), 11.0 - FollowerConfig{}.reach - 0.05);
  EXPECT_LE(follower.progress(), 11.0);
  EXPECT_EQ(follower.command(pose).vx, 0.0);  // done: the robot stands
}

TEST(Route, ParsesSegmentsWithDefaultsAndTheOperatorsBetas) {
  const Route r = parse_route(R"(
scene = "course"
start = [1.5, 0.0]
speed = 0.8
[[segment]]
name = "stairs"
to = [6.0, 0.0]
beta = 1.5
[[segment]]
to = [6.0, 3]
speed = 1.2
)",
                              "r.toml");
  EXPECT_EQ(r.scene, "course");
  ASSERT_TRUE(r.start);
  ASSERT_EQ(r.segments.size(), 2u);
  EXPECT_EQ(r.segments[0].name, "stairs");
  EXPECT_DOUBLE_EQ(r.segments[0].speed, 0.8);
  EXPECT_EQ(r.segments[0].beta, 1.5);
  EXPECT_EQ(r.segments[1].name, "segment 2");
  EXPECT_DOUBLE_EQ(r.segments[1].speed, 1.2);
  EXPECT_FALSE(r.segments[1].beta);
  EXPECT_EQ(r.segment_ends(*r.start), (std::vector<double>{4.5, 4.5 + 3.0}));
  EXPECT_DOUBLE_EQ(default_time_limit(r, *r.start), 2 * (4.5 / 0.8 + 3.0 / 1.2) + 10);
}

TEST(Route, BadFilesNameTheKey) {
  const auto error = [](const std::string& text) {
    try {
      parse_route(text, "bad.toml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("scene = \"flat\"\n").find("bad.toml: key 'segment': missing"),
            std::string::npos);
  EXPECT_NE(error("[[segment]]\nto = [1, 0]\nsped = 1\n").find("'segment[1].sped': unknown key"),
            std::string::npos);
  EXPECT_NE(error("[[segment]]\nto = [1, 0]\nspeed = 5\n").find("segment[1].speed"),
            std::string::npos);
  EXPECT_NE(error("[[segment]]\nto = [1]\n").find("'segment[1].to': expected [x, y]"),
            std::string::npos);
  EXPECT_NE(error("[[segment]]\nspeed = 1\n").find("'segment[1].to': missing"), std::string::npos);
  EXPECT_NE(error("speed = \"fast\"\n").find("'speed': expected a number"), std::string::npos);
  EXPECT_NE(error("[[segment]\n").find("bad.toml:1: invalid TOML"), std::string::npos);
  const Route r = parse_route("[[segment]]\nto = [2, 0]\n[[segment]]\nto = [2, 9]\n", "r.toml");
  try {
    check_route_extent(r, {0, 0}, -4, 4, -4, 4);
    FAIL() << "a waypoint off the scene passed";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'segment[2].to': the waypoint leaves the scene"),
              std::string::npos)
        << e.what();
  }
  const Route repeat = parse_route("[[segment]]\nto = [0, 0]\n", "r.toml");
  EXPECT_THROW(check_route_extent(repeat, {0, 0}, -4, 4, -4, 4), ConfigError);
}

TEST(Route, ShippedRoutesStayOnTheirScenes) {
  int routes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(DPPO_SOURCE_DIR "/configs/routes")) {
    const Route route = load_route(entry.path().string());
    const PlayScene scene = make_play_scene(route.scene, TerrainConfig{}, 1);
    ASSERT_TRUE(scene.terrain) << entry.path();
    const HeightField& f = scene.terrain->field;
    const Point2 start = route.start.value_or(Point2{scene.start.x, scene.start.y});
    EXPECT_NO_THROW(check_route_extent(route, start, f.x0 + 1, f.x0 + (f.nx - 1) * f.resolution - 1,
                                       f.y0 + 1, f.y0 + (f.ny - 1) * f.resolution - 1))
        << entry.path();
    for (const auto& s : route.segments) EXPECT_TRUE(s.beta) << entry.path() << " " << s.name;
    ++routes;
  }
  EXPECT_GE(routes, 2);
}

TEST(Planner, FixedAndSegmentsPlanners) {
  const BetaRange wang{-1.5, 1.5};
  auto fixed = make_planner(parse_planner("fixed:-0.5", RiskMetric::kWang, wang));
  EXPECT_EQ(fixed->beta({}), -0.5);
  auto segments = make_planner(parse_planner("segments", RiskMetric::kWang, wang));
  PlannerInput in;
  in.segment_beta = 1.5;
  EXPECT_EQ(segments->beta(in), 1.5);
  in.segment_beta.reset();
  EXPECT_EQ(segments->beta(in), 0.0);  // Wang's neutral beta where the plan says nothing
  for (const char* bad : {"fixed:7", "fixed:", "fixed:abc", "critic:alpha=2", "critic:tail=1",
                          "critic:averse=3", "segments:1", "greedy"}) {
    EXPECT_THROW(parse_planner(bad, RiskMetric::kWang, wang), std::invalid_argument) << bad;
  }
}

TEST(Planner, CriticPlannerIsCautiousWhereTheTailIsLowAndCommitsWhenCautionStalls) {
  const PlannerSpec spec =
      parse_planner("critic:threshold=1.0,hysteresis=0.5,stall_time=2,commit_time=3",
                    RiskMetric::kWang, {-1.5, 1.5});
  EXPECT_DOUBLE_EQ(spec.rule.alpha, 0.1);
  auto planner = make_planner(spec);
  // ten quantiles: alpha 0.1 reads the lowest one
  std::vector<double> safe(10, 3.0), risky(10, 3.0), between(10, 3.0);
  risky[0] = 0.2, between[0] = 1.2;
  EXPECT_DOUBLE_EQ(lower_tail(risky, 0.1), 0.2);
  EXPECT_DOUBLE_EQ(lower_tail(risky, 0.2), 1.6);
  const auto at = [&](double t, double progress, const std::vector<double>& q) {
    PlannerInput in;
    in.time = t, in.progress = progress, in.quantiles = &q;
    return planner->beta(in);
  };
  EXPECT_EQ(at(0.0, 0.0, safe), -1.5);    // clear: seeking
  EXPECT_EQ(at(1.0, 1.0, risky), 1.5);    // the tail below the threshold: averse
  EXPECT_EQ(at(1.5, 1.5, between), 1.5);  // within the hysteresis: still averse
  EXPECT_EQ(at(2.0, 2.0, safe), -1.5);    // above threshold + hysteresis: clear again
  EXPECT_EQ(at(2.5, 2.5, risky), 1.5);    // cautious at a new obstacle ...
  EXPECT_EQ(at(4.0, 2.6, risky), 1.5);    // ... stopped for 1.5 s
  EXPECT_EQ(at(4.6, 2.6, risky), -1.5);   // 2.1 s without progress: commits
  EXPECT_NE(planner->reason().find("committed"), std::string::npos);
  EXPECT_EQ(at(7.0, 2.7, risky), -1.5);  // still committed at 7.0 (until 7.6)
  EXPECT_EQ(at(7.7, 2.7, risky), 1.5);   // then cautious again
}

TEST(Navigation, TrialsOnARealPolicyAndErrorsBeforeSimulating) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("dppo_navigation_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  NavigationOptions options;
  options.checkpoint = testing::flat_checkpoint().string();
  options.routes = {write("short.toml",
                          "scene = \"flat\"\ntime_limit = 1.0\n[[segment]]\n"
                          "name = \"out\"\nto = [3, 0]\nbeta = 1.5\n")};
  options.planners = {"fixed:0", "segments", "critic"};
  options.trials = 3;
  const auto rows = navigation_experiment(options);
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& row : rows) {
    EXPECT_EQ(row.trials, 3);
    EXPECT_NEAR(row.reached + row.fell + row.stopped, 1.0, 1e-9);
    EXPECT_DOUBLE_EQ(row.time_limit, 1.0);
    ASSERT_FALSE(row.profile.samples.empty());
    EXPECT_EQ(row.segment_names, std::vector<std::string>{"out"});
  }
  // the operator's plan reached the robots: beta +1.5 on the only segment
  EXPECT_DOUBLE_EQ(rows[1].profile.beta[0], 1.5);
  EXPECT_DOUBLE_EQ(rows[0].profile.beta[0], 0.0);
  EXPECT_NE(navigation_json(rows, "c.pt").find("\"planner\""), std::string::npos);
  // bad input fails before any trial, naming the file and the key
  options.routes = {write("beta.toml", "scene = \"flat\"\n[[segment]]\nto = [3, 0]\nbeta = 7\n")};
  try {
    navigation_experiment(options);
    FAIL() << "beta 7 passed";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("beta.toml: key 'segment[1].beta'"), std::string::npos)
        << e.what();
  }
  options.routes = {write("scene.toml", "scene = \"moon\"\n[[segment]]\nto = [3, 0]\n")};
  EXPECT_THROW(navigation_experiment(options), ConfigError);
  options.routes = {(dir / "missing.toml").string()};
  EXPECT_THROW(navigation_experiment(options), std::runtime_error);
  std::filesystem::remove_all(dir);
}

// play and record on a route: one robot per planner at the route's start, the follower driving
// and the planners setting beta; the toggle swaps in the critic planner.
TEST(RouteDriver, ViewsFollowTheRouteWithOneRobotPerPlanner) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("dppo_route_view_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "r.toml") << "scene = \"flat\"\nstart = [1, 2]\n[[segment]]\nto = [4, 2]\n";
  ViewOptions view;
  view.session.checkpoint = testing::flat_checkpoint().string();
  view.route = (dir / "r.toml").string();
  view.planners = {"fixed:1.5", "critic"};
  const auto driver = prepare_view_route(view);
  ASSERT_TRUE(driver);
  ASSERT_EQ(view_robots(view), 2);
  EXPECT_EQ(view.session.start_offsets.size(), 2u);
  SessionOptions options = view.session;
  options.robots = view_robots(view);
  PlaySession session(options);
  TeleopState state = initial_state(view, session.info());
  for (int r = 0; r < 2; ++r) {  // both at the route's start
    EXPECT_NEAR(session.data(r)->qpos[0], 1.0, 1e-9);
    EXPECT_NEAR(session.data(r)->qpos[1], 2.0, 1e-9);
  }
  std::vector<int> falls_seen;
  for (int step = 0; step < 50; ++step) {
    drive_view(*driver, session, falls_seen, state);
    session.step(state);
  }
  EXPECT_DOUBLE_EQ(state.betas[0], 1.5);
  EXPECT_GT(state.commands[0][0], 0.0);  // walking towards the waypoint
  EXPECT_EQ(state.notes[0].rfind("fixed:1.5", 0), 0u) << state.notes[0];
  EXPECT_EQ(state.notes[1].rfind("critic: ", 0), 0u) << state.notes[1];
  driver->toggle_planner(0);
  EXPECT_EQ(driver->explain(0).rfind("critic", 0), 0u) << driver->explain(0);
  // a planner without a route, and betas with one, are refused
  ViewOptions bad = view;
  bad.route.clear();
  EXPECT_THROW(prepare_view_route(bad), std::invalid_argument);
  bad = view;
  bad.betas = {0.5};
  EXPECT_THROW(prepare_view_route(bad), std::invalid_argument);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dppo
