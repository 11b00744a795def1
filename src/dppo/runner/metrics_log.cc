#include "dppo/runner/metrics_log.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "dppo/util/files.h"
#include "dppo/util/json.h"

namespace dppo {

MetricsRow& MetricsRow::add(const std::string& key, double value) {
  fields_.emplace_back(key, value);
  return *this;
}

std::string MetricsRow::json() const {
  Json row = Json::object();
  for (const auto& [key, value] : fields_) {
    // counts print as integers ("iteration":3), non-finite values become null
    const bool whole = std::isfinite(value) && value == std::floor(value) && std::abs(value) < 1e15;
    row[key] = whole ? Json(static_cast<int64_t>(value)) : Json(value);
  }
  return row.dump();
}

MetricsLog::MetricsLog(const std::filesystem::path& path, bool append) : path_(path) {
  std::filesystem::create_directories(path.parent_path());
  file_.open(path, append ? std::ios::app : std::ios::trunc);
  if (!file_) throw std::runtime_error(path.string() + ": cannot open metrics log for writing");
}

void MetricsLog::write(const MetricsRow& row) {
  file_ << row.json() << "\n" << std::flush;
  if (!file_) throw std::runtime_error(path_.string() + ": write failed (disk full?)");
}

void keep_rows_through(const std::filesystem::path& path, int64_t iteration) {
  if (!std::filesystem::exists(path)) return;
  std::istringstream lines(read_regular_file(path));
  std::string kept;
  for (std::string line; std::getline(lines, line);) {
    const Json row = Json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (row.is_discarded() || !row.contains("iteration")) continue;  // torn by a kill
    if (row["iteration"].get<int64_t>() <= iteration) kept += line + "\n";
  }
  write_file_atomically(path, kept);
}

void RecentEpisodes::add(const std::vector<EpisodeRecord>& episodes) {
  for (const auto& e : episodes) {
    kept_.emplace_back(e.episode_return, e.length);
    if (kept_.size() > capacity_) kept_.pop_front();
  }
}

double RecentEpisodes::return_sum() const {
  double sum = 0;
  for (const auto& [r, l] : kept_) sum += r;
  return sum;
}

double RecentEpisodes::length_sum() const {
  double sum = 0;
  for (const auto& [r, l] : kept_) sum += l;
  return sum;
}

std::string format_duration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  } else if (s >= 60) {
    std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%lds", s);
  }
  return text;
}

}  // namespace dppo
