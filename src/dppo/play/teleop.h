// Teleoperation state of the viewer: the velocity command, each robot's beta and the view flags,
// changed by keys and gamepads through pure functions (tested without a window).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "dppo/risk/distortion.h"

namespace dppo {

enum class Key {
  kForward,    // vx up (W, Up)
  kBackward,   // vx down (S, Down)
  kLeft,       // vy up (A)
  kRight,      // vy down (D)
  kTurnLeft,   // yaw rate up (Q, Left)
  kTurnRight,  // yaw rate down (E, Right)
  kStop,       // zero command (Space)
  kBetaUp,     // beta of the selected robot(s) up (+, Page Up)
  kBetaDown,   // (-, Page Down)
  kNextRobot,  // select the next robot, then all (Tab)
  kReset,      // robots back to their start (R, Backspace)
  kPause,      // (P)
  kFollow,     // camera follows the selected robot (C)
  kOverlay,    // show / hide the overlay (H)
  kPlanner,    // on a route: the selected robot(s) swap to the critic planner and back (N)
  kQuit,       // (Escape)
};

struct TeleopLimits {
  double max_vx = 1.0, max_vy = 1.0, max_yaw_rate = 1.0;  // m/s, m/s, rad/s
  double velocity_step = 0.1, yaw_step = 0.1;             // per key press
  BetaRange beta{-1.5, 1.5};                              // betas stay in this range
  double beta_step = 0.1;
};
// Limits for a policy trained on this beta range: beta moves in 30 presses across it.
TeleopLimits teleop_limits(BetaRange beta);

struct TeleopState {
  double vx = 0, vy = 0, yaw_rate = 0;
  // per robot (vx, vy, yaw rate), e.g. from a waypoint follower; empty: every robot the above
  std::vector<std::array<double, 3>> commands;
  std::vector<double> betas;  // one per robot
  int selected = -1;          // robot the beta keys change and the overlay shows; -1 = all
  bool paused = false, follow = true, overlay = true, quit = false;
  bool reset_requested = false;           // the viewer resets the robots and clears this
  bool planner_toggle_requested = false;  // the viewer swaps planners (kPlanner), clears this
  std::vector<std::string> notes;         // per robot, what set its beta (a route's planner)
};

TeleopState apply_key(TeleopState state, Key key, const TeleopLimits& limits);

// A gamepad in GLFW's standard layout: sticks move the command continuously, the shoulder
// buttons move beta at a sixth of its range per second, A resets, Start pauses (on press).
struct GamepadInput {
  std::array<float, 6> axes{};  // left x, left y, right x, right y, left trigger, right trigger
  std::array<bool, 15> buttons{};
};
constexpr int kPadA = 0, kPadLeftBumper = 4, kPadRightBumper = 5, kPadStart = 7;
TeleopState apply_gamepad(TeleopState state, const GamepadInput& pad, const GamepadInput& previous,
                          double dt, const TeleopLimits& limits);

// One line per key binding, for --help and the overlay.
std::string key_help();

}  // namespace dppo
