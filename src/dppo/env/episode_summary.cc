#include "dppo/env/episode_summary.h"

namespace dppo {

EpisodeSummary summarize(const std::vector<EpisodeRecord>& episodes, size_t num_metrics) {
  EpisodeSummary s;
  s.metrics.assign(num_metrics, 0.0);
  s.episodes = static_cast<int64_t>(episodes.size());
  if (episodes.empty()) return s;
  for (const auto& e : episodes) {
    s.mean_return += e.episode_return;
    s.mean_length += e.length;
    s.termination_rate += e.terminated;
    for (size_t m = 0; m < num_metrics; ++m) s.metrics[m] += e.metrics[m];
  }
  const double n = static_cast<double>(episodes.size());
  s.mean_return /= n;
  s.mean_length /= n;
  s.termination_rate /= n;
  for (auto& m : s.metrics) m /= n;
  return s;
}

}  // namespace dppo
