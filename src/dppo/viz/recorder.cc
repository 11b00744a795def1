#include "dppo/viz/recorder.h"

#include <cmath>
#include <stdexcept>

#include "dppo/eval/route_driver.h"
#include "dppo/eval/timeline.h"
#include "dppo/viz/headless_gl.h"
#include "dppo/viz/renderer.h"
#include "dppo/viz/video_writer.h"

namespace dppo::viz {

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
  HeadlessGl gl;
  Renderer renderer(session.model(), width, height);
  VideoWriter video(options.out, width, height, options.fps);
  const int frames = static_cast<int>(std::lround(timeline.duration * options.fps));
  std::vector<uint8_t> rgb;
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
    renderer.draw(session, state, width, height, true);
    renderer.read_rgb(width, height, rgb);
    video.write(rgb);
  }
  video.finish();
  return video.frames();
}

}  // namespace dppo::viz
