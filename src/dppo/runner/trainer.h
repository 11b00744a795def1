// The training loop: rollout, targets, update, logging, checkpoints, resume.
//
// A run directory holds config.toml (the resolved config), metrics.jsonl (one JSON object per
// iteration), latest.pt (after every iteration) and checkpoint_<iteration>.pt (every
// runner.save_interval iterations and at the end).
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>

#include "dppo/config/train_config.h"

namespace dppo {

struct TrainOptions {
  std::filesystem::path run_dir;
  bool resume = false;                                // continue from run_dir/latest.pt
  const std::atomic<bool>* stop_requested = nullptr;  // checked between env steps
  bool print_progress = true;
};

struct TrainResult {
  int64_t iterations = 0;  // iterations completed in total (including resumed ones)
  bool interrupted = false;
  double mean_return = 0;  // over the episodes of the last iteration that had any
};

TrainResult train(const TrainConfig& config, const TrainOptions& options);

}  // namespace dppo
