#include "dppo/runner/tensorboard_writer.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

#include "dppo/util/files.h"
#include "proto/tensorboard/event.pb.h"

namespace dppo {

namespace {

double unix_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string host_name() {
  char name[256] = {};
  return gethostname(name, sizeof name - 1) == 0 ? name : "host";
}

}  // namespace

uint32_t masked_crc32c(const std::string& data) {
  const uint32_t c = crc32c(data.data(), data.size());
  return ((c >> 15) | (c << 17)) + 0xa282ead8u;
}

std::string tensorboard_tag(const std::string& metric) {
  static const std::map<std::string, std::string> tags = {
      {"mean_return", "Train/mean_reward"},
      {"mean_length", "Train/mean_episode_length"},
      {"mean_return/time", "Train/mean_reward/time"},  // step = seconds of training
      {"mean_length/time", "Train/mean_episode_length/time"},
      {"termination_rate", "Train/termination_rate"},
      {"episodes", "Train/episodes"},
      {"value_loss", "Loss/value_function"},
      {"surrogate_loss", "Loss/surrogate"},
      {"entropy", "Loss/entropy"},
      {"kl", "Loss/kl"},
      {"clip_fraction", "Loss/clip_fraction"},
      {"learning_rate", "Loss/learning_rate"},
      {"action_std", "Policy/mean_noise_std"},
      {"steps_per_s", "Perf/total_fps"},
      {"update_s", "Perf/learning_time"},
      {"elapsed_s", "Perf/elapsed_time"},
      {"total_steps", "Perf/total_steps"},
  };
  if (const auto it = tags.find(metric); it != tags.end()) return it->second;
  const std::string episode = "episode/";
  if (metric.rfind(episode, 0) == 0) return "Episode/" + metric.substr(episode.size());
  return "Train/" + metric;
}

TensorBoardWriter::TensorBoardWriter(const std::filesystem::path& dir) {
  const double now = unix_seconds();
  std::filesystem::create_directories(dir);
  path_ = dir / ("events.out.tfevents." + std::to_string(static_cast<int64_t>(now)) + "." +
                 host_name() + "." + std::to_string(getpid()) + ".dppo");
  file_.open(path_, std::ios::binary | std::ios::app);
  if (!file_) throw std::runtime_error(path_.string() + ": cannot open for writing");
  tensorboard::Event version;
  version.set_wall_time(now);
  version.set_file_version("brain.Event:2");
  version.mutable_source_metadata()->set_writer("dppo");
  write_record(version.SerializeAsString());
}

void TensorBoardWriter::write(int64_t step,
                              const std::vector<std::pair<std::string, double>>& scalars) {
  tensorboard::Event event;
  event.set_wall_time(unix_seconds());
  event.set_step(step);
  tensorboard::Summary* summary = event.mutable_summary();
  for (const auto& [name, value] : scalars) {
    if (!std::isfinite(value)) continue;  // an iteration without finished episodes, say
    tensorboard::Summary::Value* v = summary->add_value();
    v->set_tag(tensorboard_tag(name));
    v->set_simple_value(static_cast<float>(value));
  }
  write_record(event.SerializeAsString());
}

void TensorBoardWriter::write_record(const std::string& data) {
  std::string length;
  const uint64_t n = data.size();
  append_little_endian(length, n, 8);
  std::string record = length;
  append_little_endian(record, masked_crc32c(length), 4);
  record += data;
  append_little_endian(record, masked_crc32c(data), 4);
  file_.write(record.data(), static_cast<std::streamsize>(record.size()));
  file_.flush();
  if (!file_) throw std::runtime_error(path_.string() + ": write failed");
}

}  // namespace dppo
