// The critic's calibration measured where it is trained: a sample of the states training collects
// (each env's state every `every` steps) keeps the critic's predicted quantiles until the episode
// ends, and is then resolved against the discounted return realised from it. A fall ends the
// return; a time-out bootstraps from the critic's distribution at the true last state, as the
// SR(lambda) targets do, so that return is a distribution (the prediction is judged against each
// of its atoms, equally weighted). The critic is blind to beta, so it predicts the mixture over
// the betas training draws, and that is what its samples are
// (docs/experiments/critic_at_the_step.md).
//
// A prediction is a quantile distribution F (N atoms of weight 1/N). A realised return g has the
// randomised probability integral transform u ~ U[F(g-), F(g)], uniform when g is drawn from F
// itself, also when F has ties or the return distribution has atoms (a fall at a fixed step);
// for continuous returns P(u <= tau_i) is the indicator g < q_i that `dppo calibrate` counts. The
// calibration error is the mean over the critic's levels tau_i = (i + 0.5) / N of
// |P(u <= tau_i) - tau_i|; the tail shares are P(u <= 0.05) and P(u <= 0.01), the share of
// returns below the predicted 5% and 1% quantiles.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <deque>
#include <string>
#include <utility>
#include <vector>

namespace dppo {

// Sums over resolved samples of P(u <= tau) at the critic's levels and at the two tail levels,
// over all samples and over those whose episode ended in a terminal state (the quadruped's only
// one is a fall; risky_bridge's goal is one too).
struct CalibrationSums {
  std::vector<double> below;  // [N] at tau_i = (i + 0.5) / N
  double below_q05 = 0, below_q01 = 0, samples = 0;
  double terminal_below_q05 = 0, terminal_below_q01 = 0, terminal_samples = 0;

  explicit CalibrationSums(int num_quantiles = 0) : below(num_quantiles, 0.0) {}
  // One prediction (sorted quantiles) against the realised returns `atoms` (one for a fall or a
  // return observed to its end, the bootstrap's N for a time-out), each of weight 1 / atoms.
  void add(const std::vector<float>& sorted_quantiles, const std::vector<double>& atoms, bool fall);
  void add(const CalibrationSums& other);
  double error() const;  // mean over levels of |below_i / samples - tau_i|; NaN without samples
};

// P(u <= tau) for the realised return g under the sorted quantiles: 0 below F(g-), 1 above F(g),
// linear in between.
double share_below(const std::vector<float>& sorted_quantiles, double g, double tau);

struct CalibrationOptions {
  int every = 50;   // policy steps of an env between two sampled states; 0 = off
  int window = 10;  // iterations of resolved samples the figures are over
};

class TrainingCalibration {
 public:
  TrainingCalibration(int64_t envs, int num_quantiles, double gamma, CalibrationOptions options);

  // One step of every env: the critic's quantiles at s_t [E, N], the rewards [E], the episode
  // ends [E] (terminated, timed out) and the critic at the true final states [E, N] (read where
  // timed out). Samples states, accumulates their returns, resolves the finished ones.
  void observe_step(const torch::Tensor& values, const torch::Tensor& rewards,
                    const torch::Tensor& terminated, const torch::Tensor& timed_out,
                    const torch::Tensor& at_timeout);
  // Closes an iteration: its resolved samples join the window (the oldest leave it).
  void end_iteration();

  // critic/calibration_error, critic/below_q05, critic/below_q01, critic/terminal_below_q05,
  // critic/terminal_below_q01, critic/resolved, critic/terminal_resolved over the window, and
  // critic/seconds: the time this measurement took in the iteration that just ended.
  std::vector<std::pair<std::string, double>> stats() const;
  CalibrationSums window_sums() const;

  // The window survives a resume (states still waiting for their episode's end do not).
  void save(torch::serialize::OutputArchive& archive) const;
  void load(torch::serialize::InputArchive& archive);

 private:
  struct Pending {
    std::vector<float> quantiles;  // sorted
    double g = 0, discount = 1;    // the return so far and gamma^steps since the state
  };
  void resolve(int64_t env, const std::vector<double>& tail, bool terminal);

  int num_quantiles_;
  double gamma_;
  CalibrationOptions options_;
  std::vector<std::vector<Pending>> pending_;  // [env]
  std::vector<int64_t> age_;                   // [env] steps since the env's last sample
  CalibrationSums current_;
  std::deque<CalibrationSums> window_;
  double seconds_ = 0, last_seconds_ = 0;  // spent observing, this iteration and the last
};

}  // namespace dppo
