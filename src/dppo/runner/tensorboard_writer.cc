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
      {"recent_return", "Train/mean_reward_last100"},
      {"recent_length", "Train/mean_episode_length_last100"},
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
      {"collect_cores", "Perf/collection_cores"},
      {"update_cores", "Perf/learning_cores"},
      {"elapsed_s", "Perf/elapsed_time"},
      {"total_steps", "Perf/total_steps"},
  };
  if (const auto it = tags.find(metric); it != tags.end()) return it->second;
  const std::string episode = "episode/", critic = "critic/";
  if (metric.rfind(episode, 0) == 0) return "Episode/" + metric.substr(episode.size());
  if (metric.rfind(critic, 0) == 0) return "Critic/" + metric.substr(critic.size());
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

namespace {

std::string framed(const std::string& data) {
  std::string length;
  append_little_endian(length, data.size(), 8);
  std::string record = length;
  append_little_endian(record, masked_crc32c(length), 4);
  record += data;
  append_little_endian(record, masked_crc32c(data), 4);
  return record;
}

// The records of an event file in order, up to the first one that is torn or damaged.
std::vector<std::string> intact_records(const std::string& file) {
  std::vector<std::string> records;
  for (size_t at = 0; at + 12 <= file.size();) {
    const uint64_t n = read_little_endian(file, at, 8);
    if (read_little_endian(file, at + 8, 4) != masked_crc32c(file.substr(at, 8))) break;
    if (file.size() - at < 16 || n > file.size() - at - 16) break;
    std::string data = file.substr(at + 12, n);
    if (read_little_endian(file, at + 12 + n, 4) != masked_crc32c(data)) break;
    records.push_back(std::move(data));
    at += 16 + n;
  }
  return records;
}

bool time_indexed(const tensorboard::Event& event) {
  const auto& values = event.summary().value();
  return !values.empty() && values[0].tag().ends_with("/time");
}

}  // namespace

void keep_events_through(const std::filesystem::path& dir, int64_t iteration,
                         double elapsed_seconds) {
  if (!std::filesystem::is_directory(dir)) return;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.path().filename().string().starts_with("events.out.tfevents.")) continue;
    const std::string file = read_regular_file(entry.path());
    std::string kept;
    for (const auto& data : intact_records(file)) {
      tensorboard::Event event;
      if (!event.ParseFromString(data)) break;
      const double last = time_indexed(event) ? elapsed_seconds : static_cast<double>(iteration);
      if (!event.has_summary() || event.step() <= last) kept += framed(data);
    }
    if (kept != file) write_file_atomically(entry.path(), kept);
  }
}

void TensorBoardWriter::write_record(const std::string& data) {
  const std::string record = framed(data);
  file_.write(record.data(), static_cast<std::streamsize>(record.size()));
  file_.flush();
  if (!file_) throw std::runtime_error(path_.string() + ": write failed");
}

}  // namespace dppo
