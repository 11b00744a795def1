#include "dppo/eval/risk_sweep.h"

#include <torch/torch.h>

#include <cstdio>
#include <sstream>

#include "dppo/runner/env_tensors.h"
#include "dppo/runner/metrics_log.h"
#include "dppo/tasks/registry.h"

namespace dppo {

namespace {

struct Episodes {
  EnvSpec spec;
  std::vector<EpisodeRecord> records;
};

// One episode per env of the deterministic policy at a fixed beta.
Episodes run_episodes(LoadedPolicy& loaded, double beta, int episodes, uint64_t seed) {
  torch::NoGradGuard no_grad;
  auto env = make_task(loaded.config, {true, beta}, episodes);
  const EnvSpec& spec = env->spec();
  env->reset(seed);
  std::vector<EpisodeRecord> first(episodes);
  std::vector<bool> finished(episodes, false);
  int remaining = episodes;
  while (remaining > 0) {
    const auto raw = view_rows(env->obs(), episodes, spec.num_obs);
    const auto actions = loaded.policy->action_mean(loaded.policy->normalize(raw)).contiguous();
    env->step({actions.data_ptr<float>(), static_cast<size_t>(actions.numel())});
    for (auto& e : env->take_finished_episodes()) {
      if (finished[e.env]) continue;
      finished[e.env] = true;
      first[e.env] = std::move(e);
      --remaining;
    }
  }
  return {spec, std::move(first)};
}

double metric_or(const EnvSpec& spec, const EpisodeSummary& s, const std::string& name,
                 double fallback) {
  for (size_t m = 0; m < spec.episode_metrics.size(); ++m) {
    if (spec.episode_metrics[m] == name) return s.metrics[m];
  }
  return fallback;
}

}  // namespace

std::string algorithm_name(const TrainConfig& config) {
  const std::string& shaping = config.locomotion.rewards.shaping;
  if (shaping != "none") return shaping;  // the paper's reward-shaping baselines
  return is_distributional(config) ? "dppo-" + config.risk.metric : "ppo";
}

std::vector<double> default_sweep_betas(const TrainConfig& config) {
  const std::string& shaping = config.locomotion.rewards.shaping;
  if (shaping == "ppo1") return {0.0, 0.5, 1.0, 1.5, 2.0};
  if (shaping == "ppo2") return {-0.25, -0.125, 0.0, 0.125, 0.25};
  switch (risk_metric(config)) {
    case RiskMetric::kCvar:
    case RiskMetric::kVar:
      return {0.1, 0.5, 1.0};
    case RiskMetric::kWang:
      return {-1.5, -0.5, 0.0, 0.5, 1.5};
    case RiskMetric::kNeutral:
      break;
  }
  return {0.0};
}

std::vector<RiskSweepRow> risk_sweep(LoadedPolicy& loaded, const std::vector<double>& betas,
                                     int episodes, uint64_t seed) {
  std::vector<RiskSweepRow> rows;
  for (double beta : betas) {
    // the same seed for every beta: differences come from the policy, not from the gusts drawn
    const auto [spec, records] = run_episodes(loaded, beta, episodes, seed);
    const EpisodeSummary s = summarize(records, spec.episode_metrics.size());
    RiskSweepRow row{algorithm_name(loaded.config),
                     loaded.config.risk.metric,
                     beta,
                     s.episodes,
                     s.mean_return,
                     s.mean_length,
                     metric_or(spec, s, "fell", s.termination_rate),
                     metric_or(spec, s, "took_bridge", -1.0),
                     {}};
    for (size_t m = 0; m < spec.episode_metrics.size(); ++m) {
      row.task_metrics.emplace_back(spec.episode_metrics[m], s.metrics[m]);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

namespace {
// A task metric of a row, or -1 where the task has none.
double task_metric(const RiskSweepRow& r, const std::string& name) {
  for (const auto& [key, value] : r.task_metrics) {
    if (key == name) return value;
  }
  return -1.0;
}
}  // namespace

std::string format_table(const std::vector<RiskSweepRow>& rows) {
  // the task's headline column: bridge rate (risky_bridge) or velocity error (locomotion)
  const bool bridge = !rows.empty() && rows[0].bridge_rate >= 0;
  const bool velocity = !rows.empty() && task_metric(rows[0], "lin_vel_error") >= 0;
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-12s %-8s %6s %8s %11s %9s", "algorithm", "metric", "beta",
                "episodes", "mean_return", "fall_rate");
  out << line << (bridge ? " bridge_rate" : "") << (velocity ? " lin_vel_error" : "")
      << "   length\n";
  for (const auto& r : rows) {
    std::snprintf(line, sizeof line, "%-12s %-8s %6.2f %8lld %11.3f %9.3f", r.algorithm.c_str(),
                  r.metric.c_str(), r.beta, static_cast<long long>(r.episodes), r.mean_return,
                  r.fall_rate);
    out << line;
    if (bridge) std::snprintf(line, sizeof line, " %11.3f", r.bridge_rate), out << line;
    if (velocity) {
      std::snprintf(line, sizeof line, " %13.3f", task_metric(r, "lin_vel_error"));
      out << line;
    }
    std::snprintf(line, sizeof line, " %8.1f\n", r.mean_length);
    out << line;
  }
  return out.str();
}

std::string to_json(const std::vector<RiskSweepRow>& rows) {
  std::ostringstream out;
  out.precision(10);
  out << "[\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    out << "  {\"algorithm\": \"" << r.algorithm << "\", \"metric\": \"" << r.metric
        << "\", \"beta\": " << r.beta << ", \"episodes\": " << r.episodes
        << ", \"mean_return\": " << r.mean_return << ", \"fall_rate\": " << r.fall_rate
        << ", \"bridge_rate\": ";
    if (r.bridge_rate < 0) {
      out << "null";  // the task has no bridge
    } else {
      out << r.bridge_rate;
    }
    out << ", \"mean_length\": " << r.mean_length;
    for (const auto& [name, value] : r.task_metrics) out << ", \"" << name << "\": " << value;
    out << "}" << (i + 1 < rows.size() ? "," : "") << "\n";
  }
  out << "]\n";
  return out.str();
}

}  // namespace dppo
