// Per-iteration metrics as JSON lines, and the recent episodes a training curve averages.
#pragma once

#include <deque>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "dppo/env/vec_env.h"

namespace dppo {

// One JSON object with numeric fields, in insertion order.
class MetricsRow {
 public:
  MetricsRow& add(const std::string& key, double value);
  std::string json() const;
  const std::vector<std::pair<std::string, double>>& fields() const { return fields_; }

 private:
  std::vector<std::pair<std::string, double>> fields_;
};

class MetricsLog {
 public:
  MetricsLog(const std::filesystem::path& path, bool append);
  // Throws naming the file when the row cannot be written (a full disk): the run stops before
  // the iteration's checkpoint, so log and checkpoint still agree.
  void write(const MetricsRow& row);

 private:
  std::filesystem::path path_;
  std::ofstream file_;
};

// Rewrites the log at `path` (atomically) without the rows of iterations after `iteration` and
// without a torn last line; a missing file is left missing.
void keep_rows_through(const std::filesystem::path& path, int64_t iteration);

// The returns and lengths of the last `capacity` finished episodes (rsl_rl logs its mean reward
// over the last 100): a training curve that does not swing with which episodes end in one
// iteration (after a reset or a resume, episodes time out together, and the iterations between
// end only early falls).
class RecentEpisodes {
 public:
  explicit RecentEpisodes(size_t capacity = 100) : capacity_(capacity) {}
  void add(const std::vector<EpisodeRecord>& episodes);
  double count() const { return static_cast<double>(kept_.size()); }
  double return_sum() const;
  double length_sum() const;

 private:
  size_t capacity_;
  std::deque<std::pair<double, double>> kept_;  // (return, length), oldest first
};

// "1h02m", "3m05s", "12s"
std::string format_duration(double seconds);

}  // namespace dppo
