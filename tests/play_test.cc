// The parts of watching and driving a policy that need no OpenGL: teleoperation, timelines and
// play sessions.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>

#include "dppo/config/config_file.h"
#include "dppo/eval/quadruped/obstacle_course.h"
#include "dppo/eval/quadruped/step_up.h"
#include "dppo/eval/risk_sweep.h"
#include "dppo/play/play_session.h"
#include "dppo/play/teleop.h"
#include "dppo/play/timeline.h"
#include "dppo/tasks/locomotion/scenes.h"
#include "support/cli_run.h"
#include "support/test_policies.h"

namespace dppo {
namespace {

namespace fs = std::filesystem;
using dppo::testing::flat_checkpoint;
TeleopState two_robots() {
  TeleopState s;
  s.betas = {0.0, 0.0};
  return s;
}

TEST(Teleop, KeysStepTheCommandWithinLimits) {
  const TeleopLimits limits = teleop_limits({-1.5, 1.5});
  TeleopState s = two_robots();
  for (int k = 0; k < 3; ++k) s = apply_key(s, Key::kForward, limits);
  EXPECT_DOUBLE_EQ(s.vx, 0.3);  // exactly three steps, no rounding drift
  for (int k = 0; k < 20; ++k) s = apply_key(s, Key::kForward, limits);
  EXPECT_DOUBLE_EQ(s.vx, limits.max_vx);
  s = apply_key(apply_key(s, Key::kLeft, limits), Key::kTurnRight, limits);
  EXPECT_DOUBLE_EQ(s.vy, 0.1);
  EXPECT_DOUBLE_EQ(s.yaw_rate, -0.1);
  s = apply_key(s, Key::kStop, limits);
  EXPECT_EQ(s.vx, 0);
  EXPECT_EQ(s.vy, 0);
  EXPECT_EQ(s.yaw_rate, 0);
}

TEST(Teleop, BetaKeysMoveTheSelectedRobotWithinTheTrainedRange) {
  const TeleopLimits limits = teleop_limits({-1.5, 1.5});
  EXPECT_DOUBLE_EQ(limits.beta_step, 0.1);
  TeleopState s = two_robots();
  s = apply_key(s, Key::kBetaUp, limits);  // all robots
  EXPECT_DOUBLE_EQ(s.betas[0], 0.1);
  EXPECT_DOUBLE_EQ(s.betas[1], 0.1);
  s = apply_key(s, Key::kNextRobot, limits);
  EXPECT_EQ(s.selected, 0);
  s = apply_key(apply_key(s, Key::kNextRobot, limits), Key::kBetaDown, limits);
  EXPECT_EQ(s.selected, 1);
  EXPECT_DOUBLE_EQ(s.betas[0], 0.1);
  EXPECT_NEAR(s.betas[1], 0.0, 1e-12);
  s = apply_key(s, Key::kNextRobot, limits);
  EXPECT_EQ(s.selected, -1);  // back to all
  for (int k = 0; k < 40; ++k) s = apply_key(s, Key::kBetaUp, limits);
  EXPECT_DOUBLE_EQ(s.betas[0], 1.5);
  EXPECT_DOUBLE_EQ(s.betas[1], 1.5);
}

TEST(Teleop, ToggleKeysAndReset) {
  const TeleopLimits limits;
  TeleopState s = two_robots();
  EXPECT_TRUE(apply_key(s, Key::kPause, limits).paused);
  EXPECT_FALSE(apply_key(apply_key(s, Key::kPause, limits), Key::kPause, limits).paused);
  EXPECT_FALSE(apply_key(s, Key::kFollow, limits).follow);
  EXPECT_FALSE(apply_key(s, Key::kOverlay, limits).overlay);
  EXPECT_TRUE(apply_key(s, Key::kReset, limits).reset_requested);
  EXPECT_TRUE(apply_key(s, Key::kQuit, limits).quit);
  TeleopState one;
  one.betas = {0.0};
  EXPECT_EQ(apply_key(one, Key::kNextRobot, limits).selected, -1);  // nothing to select
}

TEST(Teleop, GamepadSticksDriveAndBumpersMoveBeta) {
  const TeleopLimits limits = teleop_limits({-1.5, 1.5});
  TeleopState s = two_robots();
  GamepadInput pad, idle;
  pad.axes = {-1.0f, -0.5f, 0.05f, 0, 0, 0};  // left stick up-left, right stick in its dead zone
  pad.buttons[kPadRightBumper] = true;
  s = apply_gamepad(s, pad, idle, 0.5, limits);
  EXPECT_DOUBLE_EQ(s.vx, 0.5 * limits.max_vx);
  EXPECT_DOUBLE_EQ(s.vy, limits.max_vy);
  EXPECT_EQ(s.yaw_rate, 0);
  EXPECT_DOUBLE_EQ(s.betas[0], 0.25);  // range 3 / 6 per second, for 0.5 s
  pad = {};
  pad.buttons[kPadA] = true;
  s = apply_gamepad(s, pad, idle, 0.02, limits);
  EXPECT_TRUE(s.reset_requested);
  s.reset_requested = false;
  EXPECT_FALSE(apply_gamepad(s, pad, pad, 0.02, limits).reset_requested);  // held, not pressed
}

TEST(Timeline, ParsesEventsInTimeOrderAndAppliesThemOnce) {
  const Timeline t = parse_timeline(
      "duration = 4\n"
      "[[event]]\nt = 2.0\nbeta = [-1.5, 1.5]\nreset = true\n"
      "[[event]]\nt = 0\nvx = 1\nbeta = 0.5\n",
      "tl.toml");
  ASSERT_EQ(t.events.size(), 2u);
  EXPECT_EQ(t.events[0].t, 0.0);
  TeleopState s = two_robots();
  s = apply_events(t, 0.0, 0.02, s);
  EXPECT_EQ(s.vx, 1.0);
  EXPECT_EQ(s.betas, (std::vector<double>{0.5, 0.5}));
  EXPECT_FALSE(s.reset_requested);
  s = apply_events(t, 0.02, 1.98, s);
  EXPECT_EQ(s.betas[0], 0.5);
  s = apply_events(t, 1.98, 2.0, s);  // [from, to): t = 2 belongs to the next step
  EXPECT_EQ(s.betas[0], 0.5);
  s = apply_events(t, 2.0, 2.02, s);
  EXPECT_EQ(s.betas, (std::vector<double>{-1.5, 1.5}));
  EXPECT_TRUE(s.reset_requested);
  EXPECT_EQ(s.vx, 1.0);  // values hold until changed
}

void expect_error(const std::string& text, const std::string& message) {
  try {
    parse_timeline(text, "tl.toml");
    ADD_FAILURE() << "no error for: " << text;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

TEST(Timeline, BadFilesNameTheFileAndKey) {
  expect_error("[[event]]\nt = 0\n", "tl.toml: key 'duration': missing");
  expect_error("duration = 2\nspeed = 3\n", "tl.toml: key 'speed': unknown key");
  expect_error("duration = 2\n[[event]]\nt = 0\nvz = 1\n",
               "tl.toml: [[event]] number 1, key 'vz': unknown key");
  expect_error("duration = 2\n[[event]]\nt = 3\n", "key 't': expected a time in [0, duration]");
  expect_error("duration = 2\n[[event]]\nt = 0\nvx = \"fast\"\n", "key 'vx': expected a number");
  expect_error("duration = 2\n[[event]]\nvx = 1\n", "key 't': missing");
  expect_error("duration = [\n", "tl.toml:1: invalid TOML");
  const Timeline t =
      parse_timeline("duration = 2\n[[event]]\nt = 0\nbeta = [0, 1, 2]\n", "tl.toml");
  const TeleopLimits limits = teleop_limits({-1.5, 1.5});
  EXPECT_THROW(check_timeline(t, 2, limits), ConfigError);  // 3 betas for 2 robots
  try {
    check_timeline(t, 3, limits);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("beta 2 is outside the policy's range [-1.5, 1.5]"),
              std::string::npos)
        << e.what();
  }
}

// The world a trained policy is simulated in can change under it: without torque the robot
// sinks; a key that does not exist is an error naming it.
TEST(PlaySession, WorldOverridesChangeTheSimulatedRobot) {
  auto base_height_after = [](std::vector<std::string> overrides) {
    SessionOptions options;
    options.checkpoint = flat_checkpoint();
    options.world_overrides = std::move(overrides);
    PlaySession session(options);
    TeleopState still;
    while (session.time() < 1.0) session.step(still);
    return session.data(0)->qpos[2];
  };
  const double standing = base_height_after({});
  EXPECT_GT(standing, 0.4);
  EXPECT_LT(base_height_after({"locomotion.control.torque_limit=0"}), standing - 0.15);
  try {
    base_height_after({"locomotion.control.torque_limt=1"});
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("torque_limt"), std::string::npos) << e.what();
  }
}

// Poses written into a robot's MuJoCo state on the course scene, judged as after a policy step.
TEST(PlaySession, RobotsSteppedOnThreadsMoveAsOnOneAndFollowTheirOwnCommands) {
  using Commands = std::vector<std::array<double, 3>>;
  const auto run = [](int threads, const Commands& commands) {
    SessionOptions options;
    options.checkpoint = flat_checkpoint();
    options.robots = 3;
    options.threads = threads;
    PlaySession session(options);
    TeleopState state;
    state.vx = 1.0;
    state.commands = commands;
    while (session.time() < 0.5) session.step(state);
    std::vector<std::vector<double>> q;
    for (int r = 0; r < session.robots(); ++r) {
      q.emplace_back(session.data(r)->qpos, session.data(r)->qpos + 19);
    }
    return q;
  };
  const Commands own = {{1.0, 0, 0}, {0, 0, 1.0}};  // the third robot: the shared command
  const auto one = run(1, own);
  EXPECT_EQ(one, run(2, own));
  EXPECT_EQ(one, run(0, own));
  // the same as the shared command where a robot's own equals it, else another motion
  const auto shared = run(2, {});
  EXPECT_EQ(one[0], shared[0]);
  EXPECT_NE(one[1], shared[1]);
  EXPECT_EQ(one[2], shared[2]);
}

}  // namespace
}  // namespace dppo
