// The means of a batch of finished episodes: what training logs and evaluation tables report.
#pragma once

#include <cstdint>
#include <vector>

#include "dppo/env/vec_env.h"

namespace dppo {

struct EpisodeSummary {
  int64_t episodes = 0;
  double mean_return = 0;
  double mean_length = 0;
  double termination_rate = 0;
  std::vector<double> metrics;  // means of the task's episode metrics
};
EpisodeSummary summarize(const std::vector<EpisodeRecord>& episodes, size_t num_metrics);

}  // namespace dppo
