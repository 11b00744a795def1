// The paper's step-up experiment (Table IV) in simulation: robots commanded straight at a single
// step of a given height, counted as refusals (never set a foot on top, did not fall), failures
// (tried, i.e. a foot on top or a fall, without getting up) and successes (the base up on the
// step), per step height and beta.
#pragma once

#include <string>
#include <vector>

#include "dppo/eval/quadruped/trials.h"

namespace dppo {

struct StepUpOptions : TrialOptions {
  std::vector<double> heights = {0.27, 0.41};  // m
  double duration = 6.0;                       // s per trial
};

struct StepUpRow {
  double height = 0, beta = 0;
  TrialOutcomes outcomes;  // tried: a foot on top; success: the base up on the step
};

std::vector<StepUpRow> step_up_experiment(const StepUpOptions& options);
std::string format_step_up(const std::vector<StepUpRow>& rows);
std::string step_up_json(const std::vector<StepUpRow>& rows);

}  // namespace dppo
