// Checkpoints: everything a run needs to continue or to be evaluated, in one LibTorch archive,
// sealed with a checksum that is verified before anything is parsed, and written atomically so
// an interrupted write never replaces a good one.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "dppo/algo/algorithm.h"
#include "dppo/config/train_config.h"
#include "dppo/nn/actor_critic.h"

namespace dppo {

struct TrainingState {
  int64_t iteration = 0;  // iterations completed
  int64_t total_steps = 0;
  double elapsed_seconds = 0;
  std::vector<int64_t> env_state;  // the envs' curriculum (VecEnv::curriculum_state)
};

// The config, the algorithm's state (policy, optimiser, generator, schedules) and the runner's.
void save_checkpoint(const std::filesystem::path& path, const TrainConfig& config,
                     Algorithm& algorithm, const TrainingState& state);

// Restores the algorithm in place; returns the runner's saved state.
TrainingState restore_checkpoint(const std::filesystem::path& path, Algorithm& algorithm);
// The same from the bytes of a checkpoint file (as read_regular_file gives them; another rank
// may have read them); `path` names it in errors.
TrainingState restore_checkpoint(const std::string& bytes, const std::filesystem::path& path,
                                 Algorithm& algorithm);

// A new run that starts where the checkpoint's left off, under a changed config (a fine-tune):
// its policy's weights (copy_policy_weights: a critic may now see beta) and the runner's state
// (iteration, steps, curriculum) carry over; the optimiser, random generator and schedules start
// fresh. SAC-family checkpoints are refused (their target critics and replay buffer do not carry
// over). `path` names the checkpoint in errors.
TrainingState start_from_checkpoint(const std::string& bytes, const std::filesystem::path& path,
                                    Algorithm& algorithm);

// The config a checkpoint was trained with (nothing else of it is read).
TrainConfig checkpoint_config(const std::filesystem::path& path);

// A policy rebuilt from a checkpoint alone, with the config it was trained with.
struct LoadedPolicy {
  TrainConfig config;
  ActorCritic policy{nullptr};
  TrainingState state;
};
LoadedPolicy load_policy(const std::filesystem::path& path);

}  // namespace dppo
