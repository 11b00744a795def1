#include "dppo/play/teleop.h"

#include <algorithm>
#include <cmath>

namespace dppo {

namespace {

double step_clamped(double value, double step, double limit) {
  // rounding to 1e-9 keeps repeated presses on the grid (0.1 + 0.1 + 0.1 is not 0.3 in binary)
  return std::clamp(std::round((value + step) * 1e9) / 1e9, -limit, limit);
}

void move_betas(TeleopState& state, double delta, const TeleopLimits& limits) {
  for (size_t r = 0; r < state.betas.size(); ++r) {
    if (state.selected >= 0 && static_cast<size_t>(state.selected) != r) continue;
    state.betas[r] = std::clamp(state.betas[r] + delta, limits.beta.min, limits.beta.max);
  }
}

double dead_zone(float axis) { return std::abs(axis) < 0.1f ? 0.0 : axis; }

}  // namespace

TeleopLimits teleop_limits(BetaRange beta) {
  TeleopLimits limits;
  limits.beta = beta;
  limits.beta_step = (beta.max - beta.min) / 30.0;
  return limits;
}

TeleopState apply_key(TeleopState s, Key key, const TeleopLimits& limits) {
  switch (key) {
    case Key::kForward:
      s.vx = step_clamped(s.vx, limits.velocity_step, limits.max_vx);
      break;
    case Key::kBackward:
      s.vx = step_clamped(s.vx, -limits.velocity_step, limits.max_vx);
      break;
    case Key::kLeft:
      s.vy = step_clamped(s.vy, limits.velocity_step, limits.max_vy);
      break;
    case Key::kRight:
      s.vy = step_clamped(s.vy, -limits.velocity_step, limits.max_vy);
      break;
    case Key::kTurnLeft:
      s.yaw_rate = step_clamped(s.yaw_rate, limits.yaw_step, limits.max_yaw_rate);
      break;
    case Key::kTurnRight:
      s.yaw_rate = step_clamped(s.yaw_rate, -limits.yaw_step, limits.max_yaw_rate);
      break;
    case Key::kStop:
      s.vx = s.vy = s.yaw_rate = 0;
      break;
    case Key::kBetaUp:
      move_betas(s, limits.beta_step, limits);
      break;
    case Key::kBetaDown:
      move_betas(s, -limits.beta_step, limits);
      break;
    case Key::kNextRobot: {
      const int n = static_cast<int>(s.betas.size());
      s.selected = n <= 1 ? -1 : (s.selected + 2) % (n + 1) - 1;  // 0, 1, ..., n-1, all, 0
      break;
    }
    case Key::kReset:
      s.reset_requested = true;
      break;
    case Key::kPause:
      s.paused = !s.paused;
      break;
    case Key::kFollow:
      s.follow = !s.follow;
      break;
    case Key::kOverlay:
      s.overlay = !s.overlay;
      break;
    case Key::kPlanner:
      s.planner_toggle_requested = true;
      break;
    case Key::kQuit:
      s.quit = true;
      break;
  }
  return s;
}

TeleopState apply_gamepad(TeleopState s, const GamepadInput& pad, const GamepadInput& previous,
                          double dt, const TeleopLimits& limits) {
  // stick up is negative y in GLFW; left on a stick is negative x, which is +vy and +yaw here
  s.vx = -dead_zone(pad.axes[1]) * limits.max_vx;
  s.vy = -dead_zone(pad.axes[0]) * limits.max_vy;
  s.yaw_rate = -dead_zone(pad.axes[2]) * limits.max_yaw_rate;
  const double beta_rate = (limits.beta.max - limits.beta.min) / 6.0;  // per second
  const int direction = static_cast<int>(pad.buttons[kPadRightBumper]) -
                        static_cast<int>(pad.buttons[kPadLeftBumper]);
  if (direction != 0) move_betas(s, direction * beta_rate * dt, limits);
  if (pad.buttons[kPadA] && !previous.buttons[kPadA]) s.reset_requested = true;
  if (pad.buttons[kPadStart] && !previous.buttons[kPadStart]) s.paused = !s.paused;
  return s;
}

std::string key_help() {
  return "W/S or Up/Down: forward speed; A/D: sideways speed; Q/E or Left/Right: turn rate;\n"
         "Space: stop; +/- or PageUp/PageDown: beta; Tab: select robot (then all); R: reset;\n"
         "P: pause; C: camera follows; H: overlay; N: critic planner on / off (--route); Esc:\n"
         "quit. Gamepad: left stick drives, right stick turns, bumpers change beta, A resets,\n"
         "Start pauses.";
}

}  // namespace dppo
