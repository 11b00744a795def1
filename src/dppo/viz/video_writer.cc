#include "dppo/viz/video_writer.h"

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace dppo::viz {

namespace {

std::string quoted(const std::string& text) {  // for the shell
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

bool is_directory_target(const std::string& path) { return !path.empty() && path.back() == '/'; }

}  // namespace

VideoWriter::VideoWriter(const std::string& path, int width, int height, int fps)
    : path_(path), width_(width), height_(height) {
  if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0) {
    throw std::runtime_error(
        "ffmpeg not found: recording needs it (Debian: apt-get install ffmpeg)");
  }
  if (width <= 0 || height <= 0 || fps <= 0) throw std::invalid_argument("video: bad size or fps");
  std::string output;
  if (is_directory_target(path)) {
    std::filesystem::create_directories(path);
    output = quoted(path + "frame_%05d.png");
  } else {
    if (width % 2 || height % 2) {
      throw std::invalid_argument(path + ": H.264 video needs an even width and height");
    }
    // yuv420p plays everywhere
    output = "-c:v libx264 -preset veryfast -crf 20 -pix_fmt yuv420p " + quoted(path);
  }
  const std::string command = "ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " +
                              std::to_string(width) + "x" + std::to_string(height) + " -r " +
                              std::to_string(fps) + " -i - " + output;
  std::signal(SIGPIPE, SIG_IGN);  // a dying ffmpeg must surface as a write error, not kill us
  pipe_ = popen(command.c_str(), "w");
  if (!pipe_) throw std::runtime_error(path + ": cannot start ffmpeg");
}

VideoWriter::~VideoWriter() {
  if (pipe_) pclose(pipe_);
}

void VideoWriter::write(const std::vector<uint8_t>& rgb) {
  if (rgb.size() != static_cast<size_t>(width_) * height_ * 3) {
    throw std::invalid_argument("video frame of the wrong size");
  }
  if (std::fwrite(rgb.data(), 1, rgb.size(), pipe_) != rgb.size()) {
    throw std::runtime_error(path_ + ": ffmpeg stopped taking frames (see its message above)");
  }
  ++frames_;
}

void VideoWriter::finish() {
  const int status = pclose(pipe_);
  pipe_ = nullptr;
  if (status != 0) throw std::runtime_error(path_ + ": ffmpeg failed to write the video");
}

}  // namespace dppo::viz
