#include "dppo/eval/trials.h"

#include <cstdio>
#include <random>

#include "dppo/eval/play_session.h"
#include "dppo/eval/risk_sweep.h"

namespace dppo {

TrialOutcomes tally(const std::vector<TrialRecord>& records) {
  TrialOutcomes o;
  o.trials = static_cast<int>(records.size());
  if (records.empty()) return o;
  const double share = 1.0 / o.trials;
  int successes = 0;
  for (const auto& r : records) {
    o.fell += r.fell * share;
    if (r.succeeded && !r.fell) {
      o.success += share;
      o.mean_success_time += r.success_time;
      ++successes;
    } else if (r.tried || r.fell) {
      o.failure += share;
    } else {
      o.refusal += share;
    }
  }
  if (successes > 0) o.mean_success_time /= successes;
  return o;
}

std::vector<TrialRecord> run_trials(const TrialSetup& setup, const TrialWatcher& watch) {
  SessionOptions options;
  options.checkpoint = setup.checkpoint;
  options.scene = setup.scene;
  options.fallen_hold = 2 * setup.duration;  // the fallen stay down
  options.seed = setup.seed;
  options.start_offsets = setup.offsets;
  PlaySession session(options);
  std::vector<int> feet;
  for (const char* name : {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"}) {
    feet.push_back(mj_name2id(session.model(), mjOBJ_GEOM, name));
  }
  const int robots = session.robots();
  TeleopState state;
  state.vx = setup.speed;
  state.betas.assign(robots, setup.beta);
  std::vector<TrialRecord> records(robots);
  while (session.time() < setup.duration) {
    session.step(state);
    for (int r = 0; r < robots; ++r) {
      TrialRecord& record = records[r];
      if (record.succeeded) continue;  // judged
      record.fell |= session.fallen(r);
      if (record.fell) continue;
      watch({session.model(), session.data(r), feet, session.scene().start}, record);
      if (record.succeeded) record.success_time = session.time();
    }
  }
  return records;
}

std::vector<double> trial_betas(const std::string& checkpoint, const std::vector<double>& betas) {
  return betas.empty() ? default_sweep_betas(load_policy(checkpoint).config) : betas;
}

std::vector<SpawnPose> spread_starts(int trials, double back, double across, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> behind(0.0, back), side(-across, across), yaw(-0.2, 0.2);
  std::vector<SpawnPose> offsets;
  for (int k = 0; k < trials; ++k) offsets.push_back({-behind(rng), side(rng), yaw(rng)});
  return offsets;
}

std::string outcome_columns_header() { return "trials refusal failure success    fell"; }

std::string outcome_columns(const TrialOutcomes& o) {
  char line[96];
  std::snprintf(line, sizeof line, "%6d %7.3f %7.3f %7.3f %7.3f", o.trials, o.refusal, o.failure,
                o.success, o.fell);
  return line;
}

void add_outcome_json(const TrialOutcomes& o, Json& row) {
  row["trials"] = o.trials;
  row["refusal"] = o.refusal;
  row["failure"] = o.failure;
  row["success"] = o.success;
  row["fell"] = o.fell;
  row["mean_success_time_s"] = o.mean_success_time;
}

}  // namespace dppo
