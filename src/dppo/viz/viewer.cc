#include "dppo/viz/viewer.h"

#include <GLFW/glfw3.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include "dppo/play/route_driver.h"
#include "dppo/play/timeline.h"
#include "dppo/viz/renderer.h"

namespace dppo::viz {

namespace {

std::string g_glfw_error;

std::optional<Key> key_of(int glfw_key) {
  switch (glfw_key) {
    case GLFW_KEY_W:
    case GLFW_KEY_UP:
      return Key::kForward;
    case GLFW_KEY_S:
    case GLFW_KEY_DOWN:
      return Key::kBackward;
    case GLFW_KEY_A:
      return Key::kLeft;
    case GLFW_KEY_D:
      return Key::kRight;
    case GLFW_KEY_Q:
    case GLFW_KEY_LEFT:
      return Key::kTurnLeft;
    case GLFW_KEY_E:
    case GLFW_KEY_RIGHT:
      return Key::kTurnRight;
    case GLFW_KEY_SPACE:
      return Key::kStop;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
    case GLFW_KEY_PAGE_UP:
      return Key::kBetaUp;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
    case GLFW_KEY_PAGE_DOWN:
      return Key::kBetaDown;
    case GLFW_KEY_TAB:
      return Key::kNextRobot;
    case GLFW_KEY_R:
    case GLFW_KEY_BACKSPACE:
      return Key::kReset;
    case GLFW_KEY_P:
      return Key::kPause;
    case GLFW_KEY_C:
      return Key::kFollow;
    case GLFW_KEY_H:
      return Key::kOverlay;
    case GLFW_KEY_N:
      return Key::kPlanner;
    case GLFW_KEY_ESCAPE:
      return Key::kQuit;
    default:
      return std::nullopt;
  }
}

// What the GLFW callbacks change.
struct WindowState {
  TeleopState teleop;
  TeleopLimits limits;
  Renderer* renderer = nullptr;
  bool left = false, right = false;
  double x = 0, y = 0;
};

WindowState& state_of(GLFWwindow* window) {
  return *static_cast<WindowState*>(glfwGetWindowUserPointer(window));
}

void on_key(GLFWwindow* window, int key, int, int action, int) {
  if (action == GLFW_RELEASE) return;
  auto& s = state_of(window);
  if (const auto k = key_of(key)) s.teleop = apply_key(s.teleop, *k, s.limits);
}

void on_button(GLFWwindow* window, int button, int action, int) {
  auto& s = state_of(window);
  const bool down = action == GLFW_PRESS;
  if (button == GLFW_MOUSE_BUTTON_LEFT) s.left = down;
  if (button == GLFW_MOUSE_BUTTON_RIGHT) s.right = down;
  glfwGetCursorPos(window, &s.x, &s.y);
}

void on_cursor(GLFWwindow* window, double x, double y) {
  auto& s = state_of(window);
  int width = 1, height = 1;
  glfwGetWindowSize(window, &width, &height);
  const double dx = (x - s.x) / height, dy = (y - s.y) / height;
  s.x = x, s.y = y;
  if (s.left) s.renderer->move_camera(mjMOUSE_ROTATE_V, dx, dy);
  if (s.right) s.renderer->move_camera(mjMOUSE_MOVE_V, dx, dy);
}

void on_scroll(GLFWwindow* window, double, double offset) {
  state_of(window).renderer->move_camera(mjMOUSE_ZOOM, 0, -0.05 * offset);
}

void poll_gamepad(WindowState& s, GamepadInput& previous, double dt) {
  GLFWgamepadstate pad;
  if (!glfwJoystickIsGamepad(GLFW_JOYSTICK_1) || !glfwGetGamepadState(GLFW_JOYSTICK_1, &pad)) {
    return;
  }
  GamepadInput input;
  for (int k = 0; k < 6; ++k) input.axes[k] = pad.axes[k];
  for (int k = 0; k < 15; ++k) input.buttons[k] = pad.buttons[k] == GLFW_PRESS;
  s.teleop = apply_gamepad(s.teleop, input, previous, dt, s.limits);
  previous = input;
}

GLFWwindow* open_window(const ViewOptions& options, const std::string& title) {
  if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
    throw std::runtime_error(
        "play: no display (DISPLAY is not set). `dppo play` opens a window; without a screen "
        "run it under Xvfb (xvfb-run dppo play ...) or render a video with `dppo record`");
  }
  glfwSetErrorCallback([](int, const char* text) { g_glfw_error = text; });
  if (!glfwInit()) throw std::runtime_error("play: cannot initialise GLFW: " + g_glfw_error);
  glfwWindowHint(GLFW_SAMPLES, 4);
  GLFWwindow* window =
      glfwCreateWindow(options.width, options.height, title.c_str(), nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    throw std::runtime_error("play: cannot open a window: " + g_glfw_error);
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  return window;
}

// A reset or a planner swap asked for by a key (or a timeline event).
void handle_requests(PlaySession& session, RouteDriver* driver, TeleopState& state) {
  if (state.reset_requested) {
    session.reset(), state.reset_requested = false;
    if (driver) driver->reset();
  }
  if (state.planner_toggle_requested && driver) {
    for (int r = 0; r < driver->robots(); ++r) {
      if (state.selected < 0 || state.selected == r) driver->toggle_planner(r);
    }
  }
  state.planner_toggle_requested = false;
}

}  // namespace

void run_viewer(const PlayOptions& options) {
  ViewOptions view = options.view;
  const auto driver = prepare_view_route(view);
  if (driver && !options.timeline.empty()) {
    throw std::invalid_argument("play: --timeline and --route: on a route the follower drives");
  }
  SessionOptions session_options = view.session;
  session_options.robots = view_robots(view);
  PlaySession session(session_options);
  WindowState s;
  s.teleop = initial_state(view, session.info());
  std::vector<int> falls_seen;
  s.limits = teleop_limits(session.info().beta);
  Timeline timeline;  // none: no events
  if (!options.timeline.empty()) {
    timeline = load_timeline(options.timeline);
    check_timeline(timeline, session.robots(), s.limits);
  }
  GLFWwindow* window = open_window(view, "dppo play: " + session.info().checkpoint);
  {
    Renderer renderer(session.model(), 1, 1);
    s.renderer = &renderer;
    glfwSetWindowUserPointer(window, &s);
    glfwSetKeyCallback(window, on_key);
    glfwSetMouseButtonCallback(window, on_button);
    glfwSetCursorPosCallback(window, on_cursor);
    glfwSetScrollCallback(window, on_scroll);
    std::cout << key_help() << "\n";
    GamepadInput previous_pad;
    auto last = std::chrono::steady_clock::now();
    double lag = 0;  // wall time the simulation is behind
    while (!glfwWindowShouldClose(window) && !s.teleop.quit) {
      const auto now = std::chrono::steady_clock::now();
      const double dt = std::chrono::duration<double>(now - last).count();
      last = now;
      poll_gamepad(s, previous_pad, dt);
      handle_requests(session, driver.get(), s.teleop);
      lag = s.teleop.paused ? 0 : std::min(lag + dt, 0.2);  // never more than 10 steps behind
      while (lag >= session.policy_dt()) {
        const double t = session.time();
        s.teleop = apply_events(timeline, t, t + session.policy_dt(), s.teleop);
        handle_requests(session, driver.get(), s.teleop);
        if (driver) drive_view(*driver, session, falls_seen, s.teleop);
        session.step(s.teleop);
        lag -= session.policy_dt();
      }
      if (options.quit_after > 0 && session.time() >= options.quit_after) break;
      int width = 0, height = 0;
      glfwGetFramebufferSize(window, &width, &height);
      renderer.draw(session, s.teleop, width, height, false);
      glfwSwapBuffers(window);
      glfwPollEvents();
    }
  }
  glfwDestroyWindow(window);
  glfwTerminate();
}

}  // namespace dppo::viz
