// Frames to a video file through ffmpeg (H.264 MP4, or any container ffmpeg knows by the file's
// extension) or to a numbered PNG sequence in a directory (a path ending in '/').
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace dppo::viz {

class VideoWriter {
 public:
  // Throws std::runtime_error if ffmpeg cannot be started.
  VideoWriter(const std::string& path, int width, int height, int fps);
  ~VideoWriter();  // closes without checking; call finish() to know the file is complete
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void write(const std::vector<uint8_t>& rgb);  // width x height x 3, top row first
  void finish();                                // waits for ffmpeg; throws if it failed
  int frames() const { return frames_; }

 private:
  std::string path_;
  int width_, height_;
  FILE* pipe_ = nullptr;
  int frames_ = 0;
};

}  // namespace dppo::viz
