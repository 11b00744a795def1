#include "dppo/eval/quadruped/trials.h"

#include <cstdio>
#include <map>
#include <random>

#include "dppo/eval/risk_sweep.h"
#include "dppo/play/play_session.h"

namespace dppo {

namespace {

ApproachValues approach_values(const std::vector<TrialRecord>& records) {
  ApproachValues a;
  double fell_sum = 0, kept_sum = 0;
  int fell = 0;
  for (const auto& r : records) {
    const auto& q = r.approach.quantiles;
    if (q.empty()) continue;
    if (a.quantiles.empty()) a.quantiles.assign(q.size(), 0.0);
    for (size_t i = 0; i < q.size(); ++i) a.quantiles[i] += q[i];
    a.mean += r.approach.mean;
    a.risk_value += r.approach.risk_value;
    (r.fell ? fell_sum : kept_sum) += r.approach.mean;
    fell += r.fell;
    ++a.trials;
  }
  if (a.trials == 0) return a;
  for (double& q : a.quantiles) q /= a.trials;
  a.mean /= a.trials;
  a.risk_value /= a.trials;
  if (fell > 0) a.mean_fell = fell_sum / fell;
  if (fell < a.trials) a.mean_kept = kept_sum / (a.trials - fell);
  return a;
}

// The critic at each probe line the robot's base has just passed.
void read_probes(const PlaySession& session, const TrialSetup& setup, int r, TrialRecord& record) {
  const double x = session.data(r)->qpos[0] - session.scene().start.x;
  for (const auto& [name, line] : setup.probes) {
    if (x > line && !record.probes.read(name)) {
      record.probes.add_reading(name, session.value_distribution(r, setup.beta).quantiles);
    }
  }
}

}  // namespace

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
      o.failed.push_back({r.fell, r.end_position, r.mean_speed});
    } else {
      o.refusal += share;
      o.refused.push_back({r.fell, r.end_position, r.mean_speed});
    }
  }
  if (successes > 0) o.mean_success_time /= successes;
  o.approach = approach_values(records);
  for (const auto& r : records) {
    o.traces.push_back(r.probes);
    o.traces.back().end = r.fell ? "fell" : r.succeeded ? "succeeded" : "stopped";
  }
  std::vector<const ProbeTrace*> traces;
  for (const auto& t : o.traces) traces.push_back(&t);
  o.probes = calibrate_probes(traces);
  return o;
}

std::vector<std::vector<ProbeCalibration>> pooled_probes(
    const std::vector<std::pair<std::string, const TrialOutcomes*>>& cells) {
  std::map<std::string, std::vector<const ProbeTrace*>> traces;  // by key
  for (const auto& [key, o] : cells) {
    for (const auto& t : o->traces) traces[key].push_back(&t);
  }
  std::map<std::string, std::vector<ProbeCalibration>> by_key;  // each key's once
  for (const auto& [key, list] : traces) by_key[key] = calibrate_probes(list);
  std::vector<std::vector<ProbeCalibration>> pooled;
  for (const auto& cell : cells) pooled.push_back(by_key[cell.first]);
  return pooled;
}

std::vector<TrialRecord> run_trials(const TrialSetup& setup, const TrialWatcher& watch) {
  SessionOptions options;
  options.checkpoint = setup.checkpoint;
  options.scene = setup.scene;
  options.fallen_hold = 2 * setup.duration;  // the fallen stay down
  options.seed = setup.seed;
  options.start_offsets = setup.offsets;
  options.world_overrides = setup.world_overrides;
  options.stochastic = setup.stochastic;
  options.threads = setup.threads;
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
  std::vector<double> spawn_x(robots);
  for (int r = 0; r < robots; ++r) spawn_x[r] = session.data(r)->qpos[0];
  std::vector<uint8_t> ended(robots, 0);  // fell at any time: the return ends there
  while (session.time() < setup.duration && !(setup.stop && setup.stop->load())) {
    session.step(state);
    for (int r = 0; r < robots; ++r) {
      TrialRecord& record = records[r];
      if (ended[r]) continue;
      record.probes.add_reward(session.reward(r));
      ended[r] = session.fallen(r);
      if (!ended[r]) read_probes(session, setup, r, record);
      if (record.succeeded) continue;  // judged
      record.fell |= session.fallen(r);
      if (record.fell) continue;
      const bool approaching = setup.approach_x && record.approach.quantiles.empty();
      if (approaching && session.data(r)->qpos[0] > session.scene().start.x + *setup.approach_x) {
        record.approach = session.value_distribution(r, setup.beta);
      }
      const bool tried = record.tried;
      watch({session.model(), session.data(r), feet, session.scene().start}, record);
      if (record.tried && !tried && !setup.probes.empty()) {
        record.probes.add_reading("engaged", session.value_distribution(r, setup.beta).quantiles);
      }
      if (record.succeeded) record.success_time = session.time();
    }
  }
  const SpawnPose& start = session.scene().start;
  for (int r = 0; r < robots; ++r) {
    const double* base = session.data(r)->qpos;
    records[r].end_position = {base[0] - start.x, base[1] - start.y, base[2]};
    records[r].mean_speed = (base[0] - spawn_x[r]) / session.time();
    records[r].probes.finish(
        session.info().gamma,
        ended[r] ? std::vector<double>{} : session.value_distribution(r, setup.beta).quantiles);
  }
  return records;
}

std::vector<double> trial_betas(const std::string& checkpoint, const std::vector<double>& betas,
                                bool allow_extrapolation) {
  const TrainConfig config = load_policy(checkpoint).config;
  const auto chosen = betas.empty() ? default_sweep_betas(config) : betas;
  for (double b : chosen) {
    check_policy_beta(config.risk.metric, config.risk.range(), b, allow_extrapolation);
  }
  return chosen;
}

TrialSetup trial_setup(const TrialOptions& options, double beta) {
  TrialSetup setup;
  setup.checkpoint = options.checkpoint;
  setup.speed = options.speed;
  setup.beta = beta;
  setup.seed = options.seed;
  setup.world_overrides = options.world_overrides;
  setup.stochastic = options.stochastic;
  setup.threads = options.threads;
  setup.stop = options.progress.stop;
  return setup;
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

void add_outcome_json(const TrialOutcomes& o, Json& row,
                      const std::vector<ProbeCalibration>& pooled) {
  row["trials"] = o.trials;
  row["refusal"] = o.refusal;
  row["failure"] = o.failure;
  row["success"] = o.success;
  row["fell"] = o.fell;
  row["mean_success_time_s"] = o.mean_success_time;
  if (!o.probes.empty()) row["critic_probes"] = probe_json(o.probes);
  if (!pooled.empty()) row["critic_probes_pooled"] = probe_json(pooled, false);
  const auto ends = [](const std::vector<TrialOutcomes::End>& list) {
    Json all = Json::array();
    for (const auto& e : list) {
      all.push_back(
          {{"fell", e.fell}, {"end_position", e.end_position}, {"mean_speed", e.mean_speed}});
    }
    return all;
  };
  row["failed_trials"] = ends(o.failed);
  row["refused_trials"] = ends(o.refused);
  const ApproachValues& a = o.approach;
  if (a.trials == 0) return;
  Json approach = {{"trials", a.trials},
                   {"quantiles", a.quantiles},
                   {"mean", a.mean},
                   {"risk_value", a.risk_value}};
  if (a.mean_fell) approach["mean_fell"] = *a.mean_fell;
  if (a.mean_kept) approach["mean_kept"] = *a.mean_kept;
  row["approach"] = approach;
}

}  // namespace dppo
