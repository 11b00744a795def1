// `dppo play` and `dppo record`: a trained locomotion policy on a scene, live or to a video
// (built with DPPO_WITH_VIZ).
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.h"
#include "dppo/play/teleop.h"
#include "dppo/tasks/locomotion/scenes.h"
#include "dppo/viz/recorder.h"
#include "dppo/viz/viewer.h"

namespace dppo::cli {

namespace {

struct ViewArgs {
  CheckpointOptions source;
  ViewOptions view;
  bool no_overlay = false;

  ViewOptions resolve() const {
    ViewOptions v = view;
    v.session.checkpoint = source.path();
    v.overlay = !no_overlay;
    return v;
  }
};

void add_view_options(CLI::App& command, ViewArgs& args) {
  args.source.add_to(command);
  auto& v = args.view;
  auto* scene = command.add_option("--scene", v.session.scene, "scene: " + scene_help())
                    ->capture_default_str();
  command
      .add_option("--betas", v.betas,
                  "comma-separated betas, one robot each, side by side (default: one robot at "
                  "the metric's neutral beta)")
      ->delimiter(',')
      ->check(beta_value());
  command.add_option("--spacing", v.session.spacing, "m between robots")
      ->check(in_range(0.1, 100))
      ->capture_default_str();
  command.add_option("--width", v.width, "image width in pixels")
      ->check(CLI::Range(16, 7680))
      ->capture_default_str();
  command.add_option("--height", v.height, "image height in pixels")
      ->check(CLI::Range(16, 4320))
      ->capture_default_str();
  command
      .add_option("--command", v.command,
                  "the starting command vx,vy,yaw_rate in m/s, m/s, rad/s (keys change it in "
                  "play; default 0,0,0: standing)")
      ->delimiter(',')
      ->expected(3)
      ->check(in_range(-10, 10));
  command.add_flag("--no-overlay", args.no_overlay, "hide the text and value-distribution overlay");
  command
      .add_option("--route", v.route,
                  "a route file (TOML, as navigate's): the robots follow it from its start, "
                  "their betas set by the planners (the scene is the route's)")
      ->excludes(scene);
  command.add_option("--planner", v.planners,
                     "with --route, a planner per robot: fixed:BETA | segments | "
                     "critic[:key=value,...] (repeatable; default critic)");
  command.add_option("--seed", v.session.seed, "seed of the scene's random terrain")
      ->check(seed_value())
      ->capture_default_str();
  add_threads_option(command, v.session.threads);
  add_world_overrides(command, v.session.world_overrides);
}

// before anything is simulated: ffmpeg picks the format from the extension
void check_video_target(const std::string& out) {
  if (out.ends_with("/")) return;
  for (const char* extension : {".mp4", ".mkv", ".webm", ".mov"}) {
    if (out.ends_with(extension)) return;
  }
  throw std::invalid_argument("--out " + out +
                              ": expected a video file (.mp4, .mkv, .webm, .mov) or a directory "
                              "ending in / for PNG frames");
}

}  // namespace

void add_play_command(CLI::App& app) {
  auto* command = app.add_subcommand(
      "play",
      "Watch and drive a trained locomotion policy in a window: velocity command and beta change "
      "live, several robots with different betas side by side.\nKeys: " +
          key_help());
  auto args = std::make_shared<ViewArgs>();
  auto play = std::make_shared<viz::PlayOptions>();
  add_view_options(*command, *args);
  command
      ->add_option("--quit-after", play->quit_after,
                   "close after this many simulated seconds (0: when the window closes)")
      ->check(in_range(0, 86400))
      ->capture_default_str();
  command->add_option("--timeline", play->timeline,
                      "timeline TOML file of command and beta changes (as record's), applied as "
                      "simulated time passes; keys still work");
  command->callback([args, play] {
    run_command([&] {
      viz::PlayOptions options = *play;
      options.view = args->resolve();
      viz::run_viewer(options);
      return 0;
    });
  });
}

void add_record_command(CLI::App& app) {
  auto* command = app.add_subcommand(
      "record",
      "Render a trained locomotion policy without a display to an MP4 (ffmpeg) or a PNG "
      "sequence, following a timeline file of commands and beta changes (docs/watching.md).");
  auto args = std::make_shared<ViewArgs>();
  auto record = std::make_shared<viz::RecordOptions>();
  add_view_options(*command, *args);
  command->add_option("--timeline", record->timeline, "timeline TOML file")
      ->check(CLI::ExistingFile);
  command
      ->add_option("--duration", record->duration,
                   "s to record without a timeline (robots at their betas under --command; "
                   "with --route, default the route's time limit)")
      ->check(in_range(0, 3600, true));
  command->add_option("--out", record->out, "video file (.mp4) or directory ending in / for PNGs")
      ->required();
  command->add_option("--fps", record->fps, "frames per second")
      ->check(CLI::Range(1, 120))
      ->capture_default_str();
  command->callback([args, record] {
    run_command([&] {
      check_video_target(record->out);
      viz::RecordOptions options = *record;
      options.view = args->resolve();
      const int frames = viz::record(options);
      std::cout << "wrote " << frames << " frames to " << options.out << "\n";
      return 0;
    });
  });
}

}  // namespace dppo::cli
