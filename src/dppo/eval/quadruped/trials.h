// Commanded trials, the protocol of the paper's step-up experiment and obstacle course: robots
// sent straight at an obstacle under one forward command and a fixed beta, each trial ending as a
// refusal (never engaged the obstacle, did not fall), a failure (engaged or fell, without getting
// across) or a success (got across before any fall).
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dppo/eval/cells.h"
#include "dppo/eval/quadruped/critic_probes.h"
#include "dppo/play/play_session.h"
#include "dppo/tasks/locomotion/locomotion_env.h"
#include "dppo/util/json.h"

namespace dppo {

struct TrialRecord {
  bool tried = false;       // engaged the obstacle (e.g. a foot on the step)
  bool succeeded = false;   // got across
  bool fell = false;        // fell before succeeding: a fall after getting across does not count
  double success_time = 0;  // s from the start to the first step that counted as across
  // the critic's distribution when the base first passed TrialSetup::approach_x (empty quantiles:
  // it never did): what the policy expected of the obstacle before engaging it
  ValueDistribution approach;
  ProbeTrace probes;  // the critic at TrialSetup::probes and when engaged, and what followed
  // where the base ended, m from the scene's start (x along the obstacle), and its mean forward
  // speed from its spawn over the trial: how a failure without a fall ended (a stall, a drift)
  std::array<double, 3> end_position{};
  double mean_speed = 0;
};

// The critic's view of the obstacle over the trials that passed the approach line: the quantiles
// averaged level by level (the mean distribution's quantile function), the mean and risk value,
// and the neutral value apart for the trials that went on to fall and the others.
struct ApproachValues {
  int trials = 0;
  std::vector<double> quantiles;
  double mean = 0, risk_value = 0;
  std::optional<double> mean_fell, mean_kept;
};

struct TrialOutcomes {
  int trials = 0;
  double refusal = 0, failure = 0, success = 0;  // shares of the trials, summing to 1
  double fell = 0;                               // share that fell (part of the failures)
  double mean_success_time = 0;                  // s, over the successes (0 if none)
  ApproachValues approach;
  std::vector<ProbeCalibration> probes;
  std::vector<ProbeTrace> traces;  // the trials' own, each with its end (to pool over cells)
  // where a trial ended and how fast it went: a refusal that stopped at the obstacle or one that
  // never walked, a failure that stalled on it or drifted off
  struct End {
    bool fell = false;
    std::array<double, 3> end_position{};
    double mean_speed = 0;
  };
  std::vector<End> failed, refused;
};

TrialOutcomes tally(const std::vector<TrialRecord>& records);
// The probes of several cells' trials together: a beta-blind critic predicts the mixture over the
// betas training draws, so its calibration is read over the trials of every beta of a height or
// route (`key` names the cell's height or route; cells of the same key are pooled).
std::vector<std::vector<ProbeCalibration>> pooled_probes(
    const std::vector<std::pair<std::string, const TrialOutcomes*>>& cells);

// What the step-up and the course share: the policy, the betas, the robots per cell, the
// command and the world they run in.
struct TrialOptions {
  std::string checkpoint;
  std::vector<double> betas;                 // empty: the metric's paper betas
  int trials = 20;                           // robots per cell (height or route, and beta)
  double speed = 1.0;                        // m/s forward command
  uint64_t seed = 1;                         // of the start positions
  std::vector<std::string> world_overrides;  // SessionOptions::world_overrides
  bool stochastic = false;                   // SessionOptions::stochastic
  bool allow_extrapolation = false;          // betas beyond the trained range (trial_betas)
  int threads = 1;                           // SessionOptions::threads
  CellProgress progress;                     // per height / route x beta
};

struct TrialSetup {
  std::string checkpoint;
  std::string scene;               // a play scene (scenes.h)
  std::vector<SpawnPose> offsets;  // one robot per offset from the scene's start
  double speed = 1.0;              // m/s forward command
  double beta = 0;
  double duration = 6.0;  // s
  uint64_t seed = 1;
  std::optional<double> approach_x;  // m past the scene's start: where to read the critic
  // named lines (m past the scene's start) where the critic is read as the base passes them; a
  // reading named "engaged" is taken when the watcher first sets `tried`
  std::vector<std::pair<std::string, double>> probes;
  std::vector<std::string> world_overrides;  // SessionOptions::world_overrides
  bool stochastic = false;                   // SessionOptions::stochastic
  int threads = 1;                           // SessionOptions::threads
  // set: the trials stop at the next physics step (CellProgress::stop; the cell is then cut
  // short and its caller keeps no row of it)
  const std::atomic<bool>* stop = nullptr;
};

// How far before an obstacle's edge trials read the critic (TrialSetup::approach_x): the front
// feet about 0.3 m before it, the obstacle well inside the height scan (0.8 m ahead).
constexpr double kApproachDistance = 0.6;  // m

// The state of one robot after a policy step, for a watcher to judge.
struct RobotView {
  const mjModel* model;
  const mjData* data;
  const std::vector<int>& feet;  // the four foot geoms
  const SpawnPose& scene_start;  // where the scene puts its robots, obstacles are placed from it
};

// Runs the trials of `setup`; after every policy step, watch(view, record) updates each robot's
// record (tried / succeeded) until it succeeds or falls; falls, success times and the approach
// values are kept here.
using TrialWatcher = std::function<void(const RobotView&, TrialRecord&)>;
std::vector<TrialRecord> run_trials(const TrialSetup& setup, const TrialWatcher& watch);

// The betas to run: `betas`, or where empty the ones the checkpoint's method reports.
// Each is checked against the policy's training range (check_policy_beta).
std::vector<double> trial_betas(const std::string& checkpoint, const std::vector<double>& betas,
                                bool allow_extrapolation);

// A TrialSetup's fields that come from the options (policy, command, seed, world, threads, the
// stop) at `beta`; the caller adds the scene, offsets, duration and probes.
TrialSetup trial_setup(const TrialOptions& options, double beta);

// The cells of an experiment: run_cell(item, beta) for each item (height, route) and each of
// the options' betas (trial_betas), in order, with progress; a stop returns the rows finished
// (a cell cut short is no row).
template <typename Row, typename Item, typename RunCell>
std::vector<Row> run_trial_cells(const TrialOptions& options, const std::vector<Item>& items,
                                 RunCell run_cell) {
  const auto betas = trial_betas(options.checkpoint, options.betas, options.allow_extrapolation);
  const int total = static_cast<int>(items.size() * betas.size());
  std::vector<Row> rows;
  for (const Item& item : items) {
    for (double beta : betas) {
      if (options.progress.stopped()) return rows;
      Row row = run_cell(item, beta);
      if (options.progress.stopped()) return rows;
      rows.push_back(std::move(row));
      options.progress.done(static_cast<int>(rows.size()), total);
    }
  }
  return rows;
}

// Trials' start offsets: `trials` robots up to `back` m behind the start, across [-across,
// across] m, heading within +-0.2 rad of +x.
std::vector<SpawnPose> spread_starts(int trials, double back, double across, uint64_t seed);

// The outcomes as table columns (trials refusal failure success fell) and as JSON members.
std::string outcome_columns_header();
std::string outcome_columns(const TrialOutcomes& o);
void add_outcome_json(const TrialOutcomes& o, Json& row,
                      const std::vector<ProbeCalibration>& pooled = {});

}  // namespace dppo
