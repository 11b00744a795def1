#include "dppo/viz/recorder.h"

#include <cmath>
#include <stdexcept>

#include "dppo/eval/timeline.h"
#include "dppo/viz/headless_gl.h"
#include "dppo/viz/renderer.h"
#include "dppo/viz/video_writer.h"

namespace dppo::viz {

int record(const RecordOptions& options) {
  if (options.timeline.empty() && !(options.duration > 0)) {
    throw std::invalid_argument("record: give --timeline FILE or --duration SECONDS");
  }
  SessionOptions session_options = options.view.session;
  session_options.robots = view_robots(options.view);
  PlaySession session(session_options);
  const TeleopLimits limits = teleop_limits(session.info().beta);
  Timeline timeline;
  timeline.duration = options.duration;
  if (!options.timeline.empty()) {
    timeline = load_timeline(options.timeline);
    check_timeline(timeline, session.robots(), limits);
  }
  TeleopState state = initial_state(options.view, session.info());

  const int width = options.view.width, height = options.view.height;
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
