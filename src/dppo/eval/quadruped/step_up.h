// The paper's step-up experiment (Table IV) in simulation: robots commanded straight at a single
// step of a given height, counted as refusals (never set a foot on top, did not fall), failures
// (tried, i.e. a foot on top or a fall, without getting up) and successes (the base up on the
// step), per step height and beta.
#pragma once

#include <string>
#include <vector>

#include "dppo/eval/quadruped/trials.h"

namespace dppo {

struct StepUpOptions {
  std::string checkpoint;
  std::vector<double> heights = {0.27, 0.41};  // m
  std::vector<double> betas;                   // empty: the metric's paper betas
  int trials = 20;                             // robots per height and beta
  double speed = 1.0;                          // m/s forward command
  double duration = 6.0;                       // s per trial
  uint64_t seed = 1;
  std::vector<std::string> world_overrides;  // SessionOptions::world_overrides
  bool stochastic = false;                   // SessionOptions::stochastic
  bool allow_extrapolation = false;          // betas beyond the trained range (trial_betas)
  int threads = 1;                           // SessionOptions::threads
  CellProgress progress;                     // per height / route x beta
};

struct StepUpRow {
  double height = 0, beta = 0;
  TrialOutcomes outcomes;  // tried: a foot on top; success: the base up on the step
};

std::vector<StepUpRow> step_up_experiment(const StepUpOptions& options);
std::string format_step_up(const std::vector<StepUpRow>& rows);
std::string step_up_json(const std::vector<StepUpRow>& rows);

}  // namespace dppo
