// TensorBoard event files beside metrics.jsonl, so that `tensorboard --logdir runs` shows a dppo
// run as it shows an rsl_rl one. The file is TFRecord framing (length, masked CRC-32C of the
// length, data, masked CRC-32C of the data) of tensorboard.Event protobuf messages
// (proto/tensorboard/event.proto).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace dppo {

class TensorBoardWriter {
 public:
  // Starts a new event file in `dir` (events.out.tfevents.<unix s>.<host>.<pid>.dppo: a resumed
  // run adds a file, TensorBoard reads them all) with its version record.
  explicit TensorBoardWriter(const std::filesystem::path& dir);

  // One event at `step` holding the finite values among `scalars`, each under its TensorBoard
  // tag (tensorboard_tag). Flushed, so TensorBoard sees each iteration as it ends.
  void write(int64_t step, const std::vector<std::pair<std::string, double>>& scalars);
  const std::filesystem::path& path() const { return path_; }

 private:
  void write_record(const std::string& data);

  std::filesystem::path path_;
  std::ofstream file_;
};

// What a resume keeps of the event files in `dir`: events of iterations <= `iteration`, the
// time-indexed ones (tags ending in /time, step = seconds) up to `elapsed_seconds`, and no torn
// last record. Event files are append-only, so iterations a killed run logged after its last
// checkpoint would otherwise show twice once they are re-run; a changed file is rewritten
// atomically.
void keep_events_through(const std::filesystem::path& dir, int64_t iteration,
                         double elapsed_seconds);

// rsl_rl's tag of a metrics.jsonl key: mean_return -> Train/mean_reward, value_loss ->
// Loss/value_function, action_std -> Policy/mean_noise_std, steps_per_s -> Perf/total_fps,
// episode/X -> Episode/X; other keys go under Train/.
std::string tensorboard_tag(const std::string& metric);

// TFRecord's checksum: CRC-32C (Castagnoli), rotated right by 15 bits plus 0xa282ead8.
uint32_t masked_crc32c(const std::string& data);

}  // namespace dppo
