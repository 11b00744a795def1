#include "dppo/eval/risk_sweep.h"

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "dppo/checkpoint/env_tensors.h"
#include "dppo/config/task_registry.h"
#include "dppo/env/episode_summary.h"
#include "dppo/util/json.h"

namespace dppo {

namespace {

struct Episodes {
  EnvSpec spec;
  std::vector<EpisodeRecord> records;
};

// One episode per env of the policy (its mean action, or actions drawn) at a fixed beta; nullopt
// if `progress` asks to stop first (a cell of many episodes is abandoned, not finished).
std::optional<Episodes> run_episodes(LoadedPolicy& loaded, double beta, int episodes, uint64_t seed,
                                     bool stochastic, const CellProgress& progress) {
  torch::NoGradGuard no_grad;
  auto env = make_task(loaded.config, {true, beta}, episodes);
  // the penalty curriculum where training left it, not at its start
  env->set_trained_steps(loaded.state.total_steps / std::max(1, loaded.config.env.num_envs));
  const EnvSpec& spec = env->spec();
  env->reset(seed);
  std::vector<EpisodeRecord> first(episodes);
  std::vector<bool> finished(episodes, false);
  int remaining = episodes;
  auto generator = at::make_generator<at::CPUGeneratorImpl>(seed);
  while (remaining > 0) {
    if (progress.stopped()) return std::nullopt;
    const auto obs = loaded.policy->normalize(view_rows(env->obs(), episodes, spec.num_obs));
    const auto actions = (stochastic ? loaded.policy->sampled_action(obs, generator)
                                     : loaded.policy->deterministic_action(obs))
                             .contiguous();
    env->step({actions.data_ptr<float>(), static_cast<size_t>(actions.numel())});
    for (auto& e : env->take_finished_episodes()) {
      if (finished[e.env]) continue;
      finished[e.env] = true;
      first[e.env] = std::move(e);
      --remaining;
    }
  }
  return Episodes{spec, std::move(first)};
}

double metric_or(const EnvSpec& spec, const EpisodeSummary& s, const std::string& name,
                 double fallback) {
  for (size_t m = 0; m < spec.episode_metrics.size(); ++m) {
    if (spec.episode_metrics[m] == name) return s.metrics[m];
  }
  return fallback;
}

// Standard error of the mean of the episodes' metric `name` (of `fallback` where the task has
// no such metric): sample standard deviation / sqrt(n).
template <typename Fallback>
double standard_error(const EnvSpec& spec, const std::vector<EpisodeRecord>& episodes,
                      const std::string& name, Fallback fallback) {
  const auto& names = spec.episode_metrics;
  const auto it = std::find(names.begin(), names.end(), name);
  std::vector<double> values;
  for (const auto& e : episodes) {
    values.push_back(it == names.end() ? fallback(e) : e.metrics[it - names.begin()]);
  }
  const double n = static_cast<double>(values.size());
  if (n < 2) return std::nan("");
  double mean = 0, squares = 0;
  for (double v : values) mean += v / n;
  for (double v : values) squares += (v - mean) * (v - mean);
  return std::sqrt(squares / (n - 1) / n);
}

RiskSweepRow make_row(const TrainConfig& config, double beta, const EnvSpec& spec,
                      const std::vector<EpisodeRecord>& episodes) {
  const EpisodeSummary s = summarize(episodes, spec.episode_metrics.size());
  RiskSweepRow row;
  row.algorithm = algorithm_name(config);
  row.metric = to_string(config.risk.metric);
  row.beta = beta;
  row.episodes = s.episodes;
  row.mean_length = s.mean_length;
  row.fall_rate = metric_or(spec, s, spec.fall_metric, s.termination_rate);
  row.training_return = s.mean_return;
  row.mean_return = metric_or(spec, s, spec.return_metric, s.mean_return);
  for (const auto& c : spec.report_columns) {
    row.columns.emplace_back(c.column, metric_or(spec, s, c.metric, std::nan("")));
  }
  for (size_t m = 0; m < spec.episode_metrics.size(); ++m) {
    row.task_metrics.emplace_back(spec.episode_metrics[m], s.metrics[m]);
  }
  const auto none = [](const EpisodeRecord&) { return std::nan(""); };
  row.standard_errors = {
      {"mean_return", standard_error(spec, episodes, spec.return_metric,
                                     [](const EpisodeRecord& e) { return e.episode_return; })},
      {"fall_rate", standard_error(spec, episodes, spec.fall_metric, [](const EpisodeRecord& e) {
         return e.terminated ? 1.0 : 0.0;
       })}};
  for (const auto& c : spec.report_columns) {
    row.standard_errors.emplace_back(c.column, standard_error(spec, episodes, c.metric, none));
  }
  return row;
}

}  // namespace

double RiskSweepRow::task_metric(const std::string& name) const {
  for (const auto& [key, value] : task_metrics) {
    if (key == name) return value;
  }
  return std::nan("");
}

std::vector<RiskSweepRow> risk_sweep(LoadedPolicy& loaded, const std::vector<double>& betas,
                                     int episodes, uint64_t seed, bool stochastic,
                                     const CellProgress& progress) {
  std::vector<RiskSweepRow> rows;
  for (double beta : betas) {
    // the same seed for every beta: differences come from the policy, not from the gusts drawn
    const auto cell = run_episodes(loaded, beta, episodes, seed, stochastic, progress);
    if (!cell) break;
    const auto& [spec, records] = *cell;
    const bool has_beta = spec.beta_column >= 0;
    const double shown = has_beta ? beta : neutral_beta(loaded.config.risk.metric);
    rows.push_back(make_row(loaded.config, shown, spec, records));
    rows.back().stochastic = stochastic;
    // a task without beta: one row says it all
    progress.done(rows.size(), has_beta ? betas.size() : 1);
    if (!has_beta) break;
  }
  return rows;
}

std::string format_table(const std::vector<RiskSweepRow>& rows) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-12s %-8s %6s %8s %11s %9s", "algorithm", "metric", "beta",
                "episodes", "mean_return", "fall_rate");
  out << line;
  if (!rows.empty()) {
    for (const auto& [name, value] : rows[0].columns) out << " " << name;
  }
  out << "   length\n";
  for (const auto& r : rows) {
    std::snprintf(line, sizeof line, "%-12s %-8s %6.2f %8lld %11.3f %9.3f", r.algorithm.c_str(),
                  r.metric.c_str(), r.beta, static_cast<long long>(r.episodes), r.mean_return,
                  r.fall_rate);
    out << line;
    for (const auto& [name, value] : r.columns) {
      std::snprintf(line, sizeof line, " %*.3f", static_cast<int>(name.size()), value);
      out << line;
    }
    std::snprintf(line, sizeof line, " %8.1f\n", r.mean_length);
    out << line;
  }
  return out.str();
}

std::string to_json(const std::vector<RiskSweepRow>& rows) {
  Json all = Json::array();
  for (const auto& r : rows) {
    Json row = {{"algorithm", r.algorithm},
                {"metric", r.metric},
                {"beta", r.beta},
                {"actions", r.stochastic ? "sampled" : "mean"},
                {"episodes", r.episodes},
                {"mean_return", r.mean_return},
                {"training_return", r.training_return},
                {"fall_rate", r.fall_rate}};
    for (const auto& [name, value] : r.columns) row[name] = value;
    row["mean_length"] = r.mean_length;
    for (const auto& [name, value] : r.task_metrics) row[name] = value;
    for (const auto& [name, value] : r.standard_errors) row[name + "_se"] = value;
    all.push_back(std::move(row));
  }
  return json_text(all);
}

}  // namespace dppo
