// Risk sweep: the deterministic policy (action mean) evaluated at fixed values of beta, each env
// running exactly one episode so that short (failed) episodes are not over-counted.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "dppo/checkpoint/checkpoint.h"
#include "dppo/config/method.h"
#include "dppo/eval/cells.h"

namespace dppo {

struct RiskSweepRow {
  std::string algorithm;  // ppo, dppo-wang, dppo-cvar, ppo1, ...
  std::string metric;     // the risk metric beta belongs to
  double beta = 0;
  bool stochastic = false;  // actions drawn as in training ("sampled"), not the mean
  int64_t episodes = 0;
  double mean_return = 0;      // of the task's return metric (the unshaped reward), else the reward
  double training_return = 0;  // of the reward the policy was trained on (PPO1 / PPO2: shaped)
  double mean_length = 0;
  double fall_rate = 0;  // the task's fall metric, else the early-termination rate
  std::vector<std::pair<std::string, double>> columns;       // the task's report columns
  std::vector<std::pair<std::string, double>> task_metrics;  // every episode metric's mean
  // standard errors of the mean over the episodes of mean_return, fall_rate and each report
  // column (confidence bands across evaluation spawns); JSON keys "<name>_se"
  std::vector<std::pair<std::string, double>> standard_errors;

  double task_metric(const std::string& name) const;  // NaN where the task has none
};

// The seed of the evaluation episodes of `dppo eval` and of `dppo train --eval-episodes`: one
// protocol, so that a checkpoint gets one table.
constexpr uint64_t kEvaluationSeed = 12345;

// stochastic: actions drawn as in training instead of the mean (the paper's evaluation, and
// the default, is deterministic). A cell per beta; a stop abandons the cell in progress (it may
// be many episodes long) and returns the finished rows.
std::vector<RiskSweepRow> risk_sweep(LoadedPolicy& loaded, const std::vector<double>& betas,
                                     int episodes, uint64_t seed, bool stochastic = false,
                                     const CellProgress& progress = {});

std::string format_table(const std::vector<RiskSweepRow>& rows);
std::string to_json(const std::vector<RiskSweepRow>& rows);

}  // namespace dppo
