// The training loop: rollout, targets, update, logging, checkpoints, resume.
//
// With ranks (TrainOptions::collective), each rank steps its own envs and the algorithm combines
// their learning (see distributed/data_parallel.h); metrics and steps count every rank's samples.
//
// A run directory holds config.toml (the resolved config), metrics.jsonl (one JSON object per
// iteration), latest.pt (after every iteration) and checkpoint_<iteration>.pt (every
// runner.save_interval iterations and at the end).
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>

#include "dppo/config/train_config.h"
#include "dppo/distributed/collective.h"

namespace dppo {

struct TrainOptions {
  std::filesystem::path run_dir;
  bool resume = false;                                // continue from run_dir/latest.pt
  const std::atomic<bool>* stop_requested = nullptr;  // checked between env steps
  bool print_progress = true;
  // The ranks of a distributed run (null: alone). Rank 0 alone touches run_dir: it reads the
  // checkpoint to resume from and hands it to the others, writes metrics and checkpoints.
  std::shared_ptr<Collective> collective;
  // not resuming: a new run from this checkpoint's policy and state (start_from_checkpoint)
  std::filesystem::path start_from;
};

struct TrainResult {
  int64_t iterations = 0;  // iterations completed in total (including resumed ones)
  bool interrupted = false;
  double mean_return = 0;    // over the episodes of the last iteration that had any
  uint64_t fingerprint = 0;  // of the policy's parameters at the end (identical on every rank)
};

TrainResult train(const TrainConfig& config, const TrainOptions& options);

}  // namespace dppo
