// The viewer and recorder (OpenGL): headless rendering, and `dppo play` / `dppo record` end to
// end.
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>
#include <torch/torch.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "dppo/checkpoint/checkpoint.h"
#include "dppo/config/config_file.h"
#include "dppo/play/timeline.h"
#include "dppo/viz/headless_gl.h"
#include "dppo/viz/renderer.h"
#include "support/cli_run.h"
#include "support/test_policies.h"

namespace dppo::viz {
namespace {

namespace fs = std::filesystem;
using dppo::testing::flat_checkpoint;
using dppo::testing::run_cli;
using dppo::testing::run_shell;

TEST(Render, HeadlessFrameShowsTheRobot) {
  SessionOptions options;
  options.checkpoint = flat_checkpoint();
  PlaySession session(options);
  TeleopState state;
  state.betas = {0.0};
  state.overlay = false;
  const int w = 320, h = 240;
  HeadlessGl gl;
  Renderer renderer(session.model(), w, h);
  std::vector<uint8_t> robot, empty;
  renderer.draw(session, state, w, h, true);
  renderer.read_rgb(w, h, robot);
  // the same camera with the robot 100 m away: an empty scene
  state.follow = false;
  session.data(0)->qpos[0] += 100;
  mj_forward(session.model(), session.data(0));
  renderer.draw(session, state, w, h, true);
  renderer.read_rgb(w, h, empty);
  int differing = 0;
  for (size_t p = 0; p < robot.size(); p += 3) {
    differing += std::abs(robot[p] - empty[p]) + std::abs(robot[p + 1] - empty[p + 1]) > 30;
  }
  EXPECT_GT(differing, w * h / 50) << "the robot covers under 2% of the frame";
  EXPECT_LT(differing, w * h / 2);
}

int ffprobe_frames(const fs::path& video) {
  const auto r = run_shell(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
      "-of csv=p=0 " +
      video.string());
  return r.exit_code == 0 ? std::stoi(r.output) : -1;
}

TEST(Record, TwoSecondTimelineGivesAVideoWithEveryFrame) {
  const auto dir = fs::temp_directory_path() / "dppo_viz_record";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "t.toml") << "duration = 2\n[[event]]\nt = 0\nvx = 1\nbeta = [-1, 1]\n"
                                   "[[event]]\nt = 1\nbeta = 0\n";
  const std::string common = "record --checkpoint " + flat_checkpoint().string() +
                             " --betas=-1,1 --width 320 --height 240 --timeline " +
                             (dir / "t.toml").string();
  auto r = run_cli(common + " --out " + (dir / "v.mp4").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ffprobe_frames(dir / "v.mp4"), 50);  // 2 s at 25 fps
  r = run_cli(common + " --fps 10 --out " + (dir / "png").string() + "/");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "png" / "frame_00020.png"));
  EXPECT_FALSE(fs::exists(dir / "png" / "frame_00021.png"));
}

// A recording of a route: the route's time limit is the duration, one robot per planner.
TEST(Record, ARouteIsRecordedForItsTimeLimit) {
  const auto dir = fs::temp_directory_path() / "dppo_viz_route";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "r.toml") << "scene = \"flat\"\ntime_limit = 1.0\n[[segment]]\nto = [3, 0]\n";
  const auto r = run_cli("record --checkpoint " + flat_checkpoint().string() + " --route " +
                         (dir / "r.toml").string() +
                         " --planner fixed:1 --planner critic --width 320 --height 240 --fps 5 "
                         "--out " +
                         (dir / "png").string() + "/");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "png" / "frame_00005.png"));
  EXPECT_FALSE(fs::exists(dir / "png" / "frame_00006.png"));
}

// The share of a frame's pixels the overlay changes: with and without it, one frame each.
double overlay_share(const fs::path& dir, int width, int height) {
  std::vector<std::vector<uint8_t>> frames;
  for (const char* overlay : {"", " --no-overlay"}) {
    const auto out = dir / (std::to_string(height) + (*overlay ? "_off" : "_on"));
    const auto r = run_cli("record --checkpoint " + flat_checkpoint().string() + overlay +
                           " --duration 0.04 --fps 25 --width " + std::to_string(width) +
                           " --height " + std::to_string(height) + " --out " + out.string() + "/");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const auto raw = out / "frame.rgb";
    run_shell("ffmpeg -v error -y -i " + (out / "frame_00001.png").string() +
              " -f rawvideo -pix_fmt rgb24 " + raw.string());
    std::ifstream file(raw, std::ios::binary);
    frames.emplace_back(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  }
  if (frames[0].size() != frames[1].size() || frames[0].empty()) return -1;
  size_t changed = 0;
  for (size_t p = 0; p < frames[0].size(); p += 3) {
    changed += frames[0][p] != frames[1][p] || frames[0][p + 1] != frames[1][p + 1] ||
               frames[0][p + 2] != frames[1][p + 2];
  }
  return 3.0 * changed / frames[0].size();
}

// MuJoCo's overlay font has a fixed pixel size: a small frame keeps the overlay's share of a
// 480-line one (drawn larger, averaged down) instead of being covered by it.
TEST(Record, TheOverlayKeepsItsShareOfSmallFrames) {
  const auto dir = fs::temp_directory_path() / ("dppo_viz_overlay_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const double large = overlay_share(dir, 640, 480), small = overlay_share(dir, 160, 120);
  ASSERT_GT(large, 0.0);
  EXPECT_LT(small, 1.5 * large + 0.05) << "160 x 120: " << small << ", 640 x 480: " << large;
  fs::remove_all(dir);
}

TEST(Record, BadInputGivesAClearMessage) {
  const auto dir = fs::temp_directory_path() / "dppo_viz_bad";
  fs::create_directories(dir);
  std::ofstream(dir / "junk.pt") << "not a checkpoint";
  const std::string ok = " --duration 0.1 --out " + (dir / "v.mp4").string();
  auto r = run_cli("record --checkpoint " + (dir / "junk.pt").string() + ok);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("not a readable dppo checkpoint"), std::string::npos) << r.output;
  r = run_cli("record --checkpoint " + flat_checkpoint().string() + " --scene moon" + ok);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("unknown scene 'moon'"), std::string::npos) << r.output;
  r = run_cli("record --checkpoint " + flat_checkpoint().string() + " --betas=3" + ok);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("outside the range the policy was trained on"), std::string::npos)
      << r.output;
}

TEST(Play, OpensAWindowOrSaysThereIsNoDisplay) {
  const std::string args = "play --checkpoint " + flat_checkpoint().string() + " --quit-after 0.2";
  auto r = run_cli(args, "env -u DISPLAY -u WAYLAND_DISPLAY");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no display"), std::string::npos) << r.output;
  if (run_shell("command -v xvfb-run").exit_code != 0) {
    GTEST_SKIP() << "xvfb-run is not installed (scripts/install-deps.sh installs it)";
  }
  r = run_cli(args + " --betas=-1,0,1 --scene course", "xvfb-run -a -s '-screen 0 1280x1024x24'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace
}  // namespace dppo::viz
