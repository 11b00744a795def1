// The critic against what happened in a trial: its quantiles read at named points (before an
// obstacle, at its edge, when the robot engaged it) and the discounted return the robot then
// realised from there, in training's reward and gamma. A trial that ends without a fall is
// bootstrapped from the critic's quantiles at its last state, each as one equally likely
// continuation (a fall ends the return there, as a termination does in training).
#pragma once

#include <string>
#include <vector>

#include "dppo/util/json.h"

namespace dppo {

struct ProbeReading {
  std::string name;
  int step = 0;                   // rewards of the trial before the reading
  std::vector<double> quantiles;  // ascending
  std::vector<double> realised;   // the returns realised from there (one per bootstrap value)
};

// One trial's readings, its rewards until its end or its fall, and how it ended.
class ProbeTrace {
 public:
  std::string end;  // how the trial ended: "fell", "stopped" (neither fell nor got across) or
                    // "succeeded" (set by tally)
  bool read(const std::string& name) const;  // has a reading of this name
  void add_reading(const std::string& name, std::vector<double> quantiles);
  void add_reward(double reward) { rewards_.push_back(reward); }
  // Fills every reading's realised returns: end_quantiles empty where the trial fell.
  void finish(double gamma, const std::vector<double>& end_quantiles);
  const std::vector<ProbeReading>& readings() const { return readings_; }

 private:
  std::vector<ProbeReading> readings_;
  std::vector<double> rewards_;
};

// The trials of one ending at a reading: the share of their realised returns below the
// predicted 5%, 25% and 50% quantiles (the randomised PIT of algo/value_calibration.h). Falls a
// critic sees coming lie in its low tail; a critic blind to them puts falls below every quantile.
struct OutcomeTail {
  std::string end;
  int trials = 0;
  double below_q05 = 0, below_q25 = 0, below_q50 = 0;
};

// Over the trials that have a reading of one name: the share of realised returns at or below
// each predicted quantile (a calibrated critic puts a share tau_i = (i + 0.5) / N below its
// i-th), its mean error, and the mean predicted quantiles against the realised returns.
struct ProbeCalibration {
  std::string name;
  int trials = 0;
  std::vector<double> levels, observed;
  double error = 0;                    // mean over the levels of |observed - level|
  std::vector<double> mean_quantiles;  // level by level
  double mean_predicted = 0, mean_realised = 0;
  double realised_p05 = 0, realised_p95 = 0;  // of the trials' realised returns
  std::vector<OutcomeTail> by_outcome;        // falls, stops, successes (those present)
};

std::vector<ProbeCalibration> calibrate_probes(const std::vector<const ProbeTrace*>& traces);
// with_levels = false: without the per-level arrays (levels, observed, mean_quantiles), the
// summary a table repeats for every row of a pooled cell
Json probe_json(const std::vector<ProbeCalibration>& probes, bool with_levels = true);

}  // namespace dppo
