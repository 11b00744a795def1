// `dppo play`: a window (GLFW) on a play session, driven live by keyboard, mouse and gamepad.
#pragma once

#include <string>

#include "dppo/play/play_session.h"

namespace dppo::viz {

struct PlayOptions {
  ViewOptions view;
  double quit_after = 0;  // s of simulated time after which the window closes (0: never)
  std::string timeline;   // a timeline file (play/timeline.h) applied as simulated time passes
};

// Runs until the window closes; throws std::runtime_error when no window can be opened.
void run_viewer(const PlayOptions& options);

}  // namespace dppo::viz
