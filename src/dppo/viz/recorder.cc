#include "dppo/viz/recorder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dppo/play/route_driver.h"
#include "dppo/play/timeline.h"
#include "dppo/viz/headless_gl.h"
#include "dppo/viz/renderer.h"
#include "dppo/viz/video_writer.h"

namespace dppo::viz {

namespace {

// MuJoCo's fonts (the overlay, the robots' labels) have a fixed size in pixels: a frame under
// this height is drawn an integer factor larger and averaged down, so that its text keeps the
// share of the frame it has here.
constexpr int kOverlayHeight = 480;

// rgb (width x height) from the mean of each scale x scale block of big.
void shrink(const std::vector<uint8_t>& big, int width, int height, int scale,
            std::vector<uint8_t>& rgb) {
  rgb.assign(static_cast<size_t>(width) * height * 3, 0);
  const size_t big_row = static_cast<size_t>(width) * scale * 3;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int dy = 0; dy < scale; ++dy) {
          for (int dx = 0; dx < scale; ++dx) {
            sum += big[(y * scale + dy) * big_row + (x * scale + dx) * 3 + c];
          }
        }
        rgb[(static_cast<size_t>(y) * width + x) * 3 + c] =
            static_cast<uint8_t>((sum + scale * scale / 2) / (scale * scale));
      }
    }
  }
}

}  // namespace

int record(const RecordOptions& options) {
  ViewOptions view = options.view;
  double time_limit = 0;
  const auto driver = prepare_view_route(view, &time_limit);
  if (driver && !options.timeline.empty()) {
    throw std::invalid_argument("record: --timeline and --route: on a route the follower drives");
  }
  if (options.timeline.empty() && !(options.duration > 0) && !driver) {
    throw std::invalid_argument("record: give --timeline FILE, --duration SECONDS or --route FILE");
  }
  SessionOptions session_options = view.session;
  session_options.robots = view_robots(view);
  PlaySession session(session_options);
  const TeleopLimits limits = teleop_limits(session.info().beta);
  Timeline timeline;
  timeline.duration = options.duration > 0 ? options.duration : time_limit;
  if (!options.timeline.empty()) {
    timeline = load_timeline(options.timeline);
    check_timeline(timeline, session.robots(), limits);
  }
  TeleopState state = initial_state(view, session.info());
  std::vector<int> falls_seen;

  const int width = view.width, height = view.height;
  const int scale = std::max(1, (kOverlayHeight + height - 1) / height);
  HeadlessGl gl;
  Renderer renderer(session.model(), width * scale, height * scale);
  VideoWriter video(options.out, width, height, options.fps);
  const int frames = static_cast<int>(std::lround(timeline.duration * options.fps));
  std::vector<uint8_t> rgb, big;
  double clock = 0;  // timeline time; the simulation follows it in policy steps
  for (int frame = 0; frame < frames; ++frame) {
    const double frame_time = static_cast<double>(frame) / options.fps;
    while (clock <= frame_time + 1e-9) {
      state = apply_events(timeline, clock, clock + session.policy_dt(), state);
      if (state.reset_requested) session.reset(), state.reset_requested = false;
      if (driver) drive_view(*driver, session, falls_seen, state);
      session.step(state);
      clock += session.policy_dt();
    }
    renderer.draw(session, state, width * scale, height * scale, true);
    renderer.read_rgb(width * scale, height * scale, scale > 1 ? big : rgb);
    if (scale > 1) shrink(big, width, height, scale, rgb);
    video.write(rgb);
  }
  video.finish();
  return video.frames();
}

}  // namespace dppo::viz
