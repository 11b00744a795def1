// The deployable part of a trained policy as plain arrays: observation normalisation, the actor's
// layers (deterministic action = actor mean, squashed for SAC) and, optionally, the critic's. Every
// export format is written from this one description.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dppo/checkpoint/checkpoint.h"

namespace dppo {

struct DenseLayer {
  int64_t inputs = 0, outputs = 0;
  std::vector<float> weight;  // row-major [outputs, inputs]
  std::vector<float> bias;    // [outputs]
};

struct ExportedPolicy {
  int64_t num_obs = 0;  // beta included
  int64_t num_actions = 0;
  int64_t beta_column = 0;
  std::string activation;
  std::vector<float> mean, scale;       // normalised obs = (obs - mean) * scale
  std::vector<DenseLayer> actor;        // its output is the action ...
  double action_limit = 0;              // ... or, if > 0, action_limit * tanh(output) (SAC, DSAC)
  std::vector<DenseLayer> critic;       // empty unless exported with the critic
  std::vector<int64_t> critic_columns;  // observation columns the critic reads
  // metadata
  std::string task, algorithm, metric, sign_convention, observation_layout;
  double beta_min = 0, beta_max = 0;
  std::string deployment;  // JSON: joint order, pose, gains, rate... (config/task_registry.h)
};

// Every metadata field as one JSON object (TorchScript's `metadata`, the runtime file's header).
std::string metadata_json(const ExportedPolicy& policy);

// Throws std::runtime_error if the policy's task has no beta column, or the critic is asked of a
// SAC policy (its Q(s, a) is not exported).
ExportedPolicy extract_policy(const LoadedPolicy& loaded, bool with_critic);

void write_runtime_file(const ExportedPolicy& policy, const std::string& path);
void write_torchscript(const ExportedPolicy& policy, const std::string& path);
void write_onnx(const ExportedPolicy& policy, const std::string& path);

}  // namespace dppo
