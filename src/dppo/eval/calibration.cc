#include "dppo/eval/calibration.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "dppo/checkpoint/env_tensors.h"
#include "dppo/config/make_algorithm.h"
#include "dppo/config/task_registry.h"
#include "dppo/eval/risk_sweep.h"
#include "dppo/risk/distortion.h"
#include "dppo/util/json.h"

namespace dppo {

void CalibrationCounts::add(std::vector<float> quantiles, double realised_return) {
  std::sort(quantiles.begin(), quantiles.end());
  for (size_t i = 0; i < quantiles.size(); ++i) below_[i] += realised_return <= quantiles[i];
  ++samples_;
}

void CalibrationCounts::add(const CalibrationCounts& other) {
  if (other.below_.size() != below_.size()) {
    throw std::invalid_argument("calibration: counts of different quantile numbers");
  }
  for (size_t i = 0; i < below_.size(); ++i) below_[i] += other.below_[i];
  samples_ += other.samples_;
}

std::vector<double> CalibrationCounts::levels() const {
  std::vector<double> tau(below_.size());
  for (size_t i = 0; i < tau.size(); ++i) tau[i] = (i + 0.5) / static_cast<double>(tau.size());
  return tau;
}

std::vector<double> CalibrationCounts::observed() const {
  std::vector<double> shares(below_.size(), std::nan(""));
  for (size_t i = 0; samples_ > 0 && i < shares.size(); ++i) {
    shares[i] = static_cast<double>(below_[i]) / static_cast<double>(samples_);
  }
  return shares;
}

double CalibrationCounts::error() const {
  const auto tau = levels(), seen = observed();
  double sum = 0;
  for (size_t i = 0; i < tau.size(); ++i) sum += std::abs(seen[i] - tau[i]);
  return sum / static_cast<double>(tau.size());
}

namespace {

// One env's episode so far: the critic's quantiles at each state and the rewards after them.
struct Trajectory {
  std::vector<std::vector<float>> quantiles;
  std::vector<double> rewards;
  bool done = false;
};

ValueSnapshot snapshot(RiskMetric metric, double beta, int step, const std::vector<float>& q) {
  ValueSnapshot s{beta, step, std::vector<double>(q.begin(), q.end()), 0, 0};
  std::sort(s.quantiles.begin(), s.quantiles.end());
  for (double v : s.quantiles) s.mean += v / static_cast<double>(s.quantiles.size());
  s.distorted = distorted_value(metric, beta, s.quantiles);
  return s;
}

// Discounted returns from every state of a finished episode, bootstrapped from the critic's mean
// at a timeout (training bootstraps there too), added to the counts.
void finish(Trajectory& t, double bootstrap, double gamma, CalibrationCounts& counts) {
  double g = bootstrap;
  for (size_t k = t.rewards.size(); k-- > 0;) {
    g = t.rewards[k] + gamma * g;
    counts.add(t.quantiles[k], g);
  }
  t.done = true;
}

std::vector<float> row(const torch::Tensor& values, int64_t e) {
  const auto r = values[e].contiguous();
  return {r.data_ptr<float>(), r.data_ptr<float>() + r.numel()};
}

CalibrationResult calibrate_at(LoadedPolicy& loaded, double beta, const CalibrationOptions& o) {
  torch::NoGradGuard no_grad;
  const int n = o.episodes;
  auto env = make_task(loaded.config, {true, beta}, n);
  env->set_trained_steps(loaded.state.total_steps / std::max(1, loaded.config.env.num_envs));
  const EnvSpec& spec = env->spec();
  env->reset(o.seed);
  const RiskMetric metric = loaded.config.risk.metric;
  CalibrationResult result{beta, CalibrationCounts(loaded.policy->shape().critic_outputs), {}};
  std::vector<Trajectory> episodes(n);
  int remaining = n;
  auto generator = at::make_generator<at::CPUGeneratorImpl>(o.seed);
  while (remaining > 0) {
    const auto obs = loaded.policy->normalize(view_rows(env->obs(), n, spec.num_obs));
    const auto quantiles = loaded.policy->critic_values(obs);
    const auto actions = (o.stochastic ? loaded.policy->sampled_action(obs, generator)
                                       : loaded.policy->deterministic_action(obs))
                             .contiguous();
    env->step({actions.data_ptr<float>(), static_cast<size_t>(actions.numel())});
    // the critic at the last states of timed-out episodes, only in steps that have one
    const auto timed_out = env->timed_out();
    torch::Tensor final_values;
    if (std::any_of(timed_out.begin(), timed_out.end(), [](uint8_t t) { return t != 0; })) {
      final_values = loaded.policy->critic_values(
          loaded.policy->normalize(view_rows(env->final_obs(), n, spec.num_obs)));
    }
    for (int e = 0; e < n; ++e) {
      Trajectory& t = episodes[e];
      if (t.done) continue;
      t.quantiles.push_back(row(quantiles, e));
      t.rewards.push_back(env->rewards()[e]);
      const int step = static_cast<int>(t.rewards.size()) - 1;
      if (e == 0 && std::count(o.snapshot_steps.begin(), o.snapshot_steps.end(), step)) {
        result.snapshots.push_back(snapshot(metric, beta, step, t.quantiles.back()));
      }
      if (!env->terminated()[e] && !timed_out[e]) continue;
      const double bootstrap = timed_out[e] ? final_values[e].mean().item<double>() : 0.0;
      finish(t, bootstrap, discount(loaded.config), result.counts);
      t = Trajectory{{}, {}, true};  // free its memory
      --remaining;
    }
  }
  return result;
}

}  // namespace

std::vector<CalibrationResult> calibrate(LoadedPolicy& loaded, const CalibrationOptions& options) {
  if (!loaded.config.critic.distributional()) {
    throw std::runtime_error(
        "calibrate: the policy's critic predicts an expected value, not "
        "quantiles (critic.kind = expected)");
  }
  std::vector<double> betas = options.betas;
  if (betas.empty()) betas = default_sweep_betas(loaded.config);
  for (double b : betas) {
    check_policy_beta(loaded.config.risk.metric, loaded.config.risk.range(), b,
                      options.allow_extrapolation);
  }
  std::vector<CalibrationResult> results;
  for (double beta : betas) {
    if (options.progress.stopped()) break;
    results.push_back(calibrate_at(loaded, beta, options));
    options.progress.done(results.size(), betas.size());
  }
  return results;
}

CalibrationCounts pooled_counts(const std::vector<CalibrationResult>& results) {
  if (results.empty()) return CalibrationCounts(1);
  CalibrationCounts pooled = results.front().counts;
  for (size_t k = 1; k < results.size(); ++k) pooled.add(results[k].counts);
  return pooled;
}

namespace {
std::string calibration_line(const std::string& label, const CalibrationCounts& counts) {
  const auto seen = counts.observed();
  const auto at = [&](double tau) {
    return seen[std::min(seen.size() - 1, static_cast<size_t>(tau * seen.size()))];
  };
  char line[160];
  std::snprintf(line, sizeof line, "%7s %8lld %18.4f  %.3f / %.3f / %.3f\n", label.c_str(),
                static_cast<long long>(counts.samples()), counts.error(), at(0.1), at(0.5),
                at(0.9));
  return line;
}
}  // namespace

std::string format_calibration(const std::vector<CalibrationResult>& results) {
  std::ostringstream out;
  out << "   beta  samples  calibration error  observed at tau = 0.1 / 0.5 / 0.9\n";
  for (const auto& r : results) {
    char beta[16];
    std::snprintf(beta, sizeof beta, "%.3f", r.beta);
    out << calibration_line(beta, r.counts);
  }
  if (results.size() > 1) out << calibration_line("pooled", pooled_counts(results));
  return out.str();
}

std::string calibration_json(const LoadedPolicy& loaded,
                             const std::vector<CalibrationResult>& results) {
  Json rows = Json::array(), distributions = Json::array();
  for (const auto& r : results) {
    const auto tau = r.counts.levels(), seen = r.counts.observed();
    for (size_t i = 0; i < tau.size(); ++i) {
      rows.push_back({{"beta", r.beta},
                      {"tau", tau[i]},
                      {"observed", seen[i]},
                      {"samples", r.counts.samples()},
                      {"calibration_error", r.counts.error()}});
    }
    for (const auto& s : r.snapshots) {
      distributions.push_back({{"beta", s.beta},
                               {"step", s.step},
                               {"quantiles", s.quantiles},
                               {"mean", s.mean},
                               {"distorted", s.distorted}});
    }
  }
  Json all = {{"task", loaded.config.task},
              {"algorithm", algorithm_name(loaded.config)},
              {"metric", to_string(loaded.config.risk.metric)},
              {"gamma", discount(loaded.config)},
              {"critic_sees_beta", loaded.config.policy.critic_sees_beta},
              {"rows", rows},
              {"distributions", distributions}};
  if (results.size() > 1) {
    const CalibrationCounts pooled = pooled_counts(results);
    std::vector<double> betas;
    for (const auto& r : results) betas.push_back(r.beta);
    all["pooled"] = {{"betas", betas},
                     {"tau", pooled.levels()},
                     {"observed", pooled.observed()},
                     {"samples", pooled.samples()},
                     {"calibration_error", pooled.error()}};
  }
  return json_text(all);
}

}  // namespace dppo
