// Calibration of the critic, the paper's open question ("how well the estimated value
// distribution matches the true return distribution"): from the states the deterministic policy
// visits at a fixed beta, the share of realised discounted returns below each predicted quantile.
// A calibrated critic puts a share tau of the returns below its tau-quantile.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dppo/checkpoint/checkpoint.h"
#include "dppo/eval/cells.h"

namespace dppo {

// Counts, per quantile level, of returns at or below the predicted quantile.
class CalibrationCounts {
 public:
  explicit CalibrationCounts(int num_quantiles) : below_(num_quantiles, 0) {}
  // One state: its predicted quantiles (any order) and the return realised from it.
  void add(std::vector<float> quantiles, double realised_return);
  void add(const CalibrationCounts& other);  // the states of both (the same N)
  int64_t samples() const { return samples_; }
  // The quantile levels tau_i = (i + 0.5) / N the critic is trained on, and the observed shares.
  std::vector<double> levels() const;
  std::vector<double> observed() const;
  // Mean over the levels of |observed - tau|: 0 for a calibrated critic.
  double error() const;

 private:
  std::vector<int64_t> below_;
  int64_t samples_ = 0;
};

struct ValueSnapshot {  // the critic's distribution at one state (the paper's Figure 1, bottom)
  double beta = 0;
  int step = 0;                    // policy steps into the episode
  std::vector<double> quantiles;   // sorted
  double mean = 0, distorted = 0;  // the neutral value and the risk value at beta
};

struct CalibrationResult {
  double beta = 0;
  CalibrationCounts counts{1};
  std::vector<ValueSnapshot> snapshots;
};

struct CalibrationOptions {
  std::vector<double> betas;  // empty: the metric's sweep betas
  int episodes = 100;         // one per env, like the risk sweep
  uint64_t seed = 1;
  std::vector<int> snapshot_steps = {0, 50, 150};  // of env 0's episode
  // actions drawn as in training (the policy the critic estimates) instead of the mean
  bool stochastic = false;
  bool allow_extrapolation = false;  // betas beyond the trained range (check_policy_beta)
  CellProgress progress;             // a cell per beta
};

// Throws std::runtime_error if the policy's critic is not distributional.
std::vector<CalibrationResult> calibrate(LoadedPolicy& loaded, const CalibrationOptions& options);

// The states of every beta together: what a critic blind to beta predicts is the mixture over the
// betas it trained on, so its calibration is read pooled (with the betas spread over the trained
// range); per beta it is read against a distribution it does not predict.
CalibrationCounts pooled_counts(const std::vector<CalibrationResult>& results);

// One row per beta, then (for more than one beta) the pooled row.
std::string format_calibration(const std::vector<CalibrationResult>& results);
std::string calibration_json(const LoadedPolicy& loaded,
                             const std::vector<CalibrationResult>& results);

}  // namespace dppo
