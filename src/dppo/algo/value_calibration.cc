#include "dppo/algo/value_calibration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace dppo {

namespace {

// F(g-) and F(g) of the quantile distribution: the shares of atoms below and at most g
std::pair<double, double> cdf_around(const std::vector<float>& q, double g) {
  const auto n = static_cast<double>(q.size());
  const auto lo = std::lower_bound(q.begin(), q.end(), g, [](float a, double b) { return a < b; });
  const auto hi = std::upper_bound(lo, q.end(), g, [](double a, float b) { return a < b; });
  return {static_cast<double>(lo - q.begin()) / n, static_cast<double>(hi - q.begin()) / n};
}

double share(std::pair<double, double> cdf, double tau) {
  const auto [lo, hi] = cdf;
  if (tau <= lo) return 0;
  if (tau >= hi) return 1;
  return (tau - lo) / (hi - lo);
}

double level(int i, int n) { return (i + 0.5) / n; }

}  // namespace

double share_below(const std::vector<float>& sorted_quantiles, double g, double tau) {
  return share(cdf_around(sorted_quantiles, g), tau);
}

void CalibrationSums::add(const std::vector<float>& q, const std::vector<double>& atoms,
                          bool terminal) {
  const int n = static_cast<int>(below.size());
  const double w = 1.0 / static_cast<double>(atoms.size());
  double q05 = 0, q01 = 0;
  for (double g : atoms) {
    const auto cdf = cdf_around(q, g);
    for (int i = 0; i < n; ++i) below[i] += w * share(cdf, level(i, n));
    q05 += w * share(cdf, 0.05);
    q01 += w * share(cdf, 0.01);
  }
  below_q05 += q05, below_q01 += q01, samples += 1;
  if (terminal) terminal_below_q05 += q05, terminal_below_q01 += q01, terminal_samples += 1;
}

void CalibrationSums::add(const CalibrationSums& o) {
  if (below.size() < o.below.size()) below.resize(o.below.size(), 0.0);
  for (size_t i = 0; i < o.below.size(); ++i) below[i] += o.below[i];
  below_q05 += o.below_q05, below_q01 += o.below_q01, samples += o.samples;
  terminal_below_q05 += o.terminal_below_q05, terminal_below_q01 += o.terminal_below_q01;
  terminal_samples += o.terminal_samples;
}

double CalibrationSums::error() const {
  if (samples <= 0 || below.empty()) return std::nan("");
  const int n = static_cast<int>(below.size());
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += std::abs(below[i] / samples - level(i, n));
  return sum / n;
}

TrainingCalibration::TrainingCalibration(int64_t envs, int num_quantiles, double gamma,
                                         CalibrationOptions options)
    : num_quantiles_(num_quantiles),
      gamma_(gamma),
      options_(options),
      pending_(envs),
      age_(envs),
      current_(num_quantiles) {
  // spread the sampled steps over the envs
  for (int64_t e = 0; e < envs && options_.every > 0; ++e) age_[e] = e % options_.every;
}

void TrainingCalibration::observe_step(const torch::Tensor& values, const torch::Tensor& rewards,
                                       const torch::Tensor& terminated,
                                       const torch::Tensor& timed_out,
                                       const torch::Tensor& at_timeout) {
  if (options_.every <= 0) return;
  const auto start = std::chrono::steady_clock::now();
  const auto v = values.to(torch::kFloat).contiguous();
  const auto r = rewards.to(torch::kDouble).contiguous();
  const auto term = terminated.to(torch::kFloat).contiguous();
  const auto out = timed_out.to(torch::kFloat).contiguous();
  const int64_t envs = static_cast<int64_t>(pending_.size());
  const int n = num_quantiles_;
  for (int64_t e = 0; e < envs; ++e) {
    if (++age_[e] >= options_.every) {
      age_[e] = 0;
      const float* row = v.data_ptr<float>() + e * n;
      Pending p{{row, row + n}, 0, 1};
      std::sort(p.quantiles.begin(), p.quantiles.end());
      pending_[e].push_back(std::move(p));
    }
    const double reward = r.data_ptr<double>()[e];
    for (auto& p : pending_[e]) p.g += p.discount * reward, p.discount *= gamma_;
    if (term.data_ptr<float>()[e] > 0) {
      resolve(e, {}, true);
    } else if (out.data_ptr<float>()[e] > 0) {
      const auto tail = at_timeout[e].to(torch::kDouble).contiguous();
      const double* z = tail.data_ptr<double>();
      resolve(e, {z, z + tail.numel()}, false);
    }
  }
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// a time-out's tail is the critic's quantiles at the true last state, discounted by gamma^(steps
// since the sampled state), as the state's discount stands after the last reward
void TrainingCalibration::resolve(int64_t env, const std::vector<double>& tail, bool terminal) {
  std::vector<double> atoms;
  for (const auto& p : pending_[env]) {
    atoms.assign(1, p.g);
    if (!tail.empty()) {
      atoms.resize(tail.size());
      for (size_t j = 0; j < tail.size(); ++j) atoms[j] = p.g + p.discount * tail[j];
    }
    current_.add(p.quantiles, atoms, terminal);
  }
  pending_[env].clear();
}

void TrainingCalibration::end_iteration() {
  if (options_.every <= 0) return;
  window_.push_back(std::move(current_));
  current_ = CalibrationSums(num_quantiles_);
  last_seconds_ = seconds_, seconds_ = 0;
  while (static_cast<int>(window_.size()) > std::max(1, options_.window)) window_.pop_front();
}

CalibrationSums TrainingCalibration::window_sums() const {
  CalibrationSums sums(num_quantiles_);
  for (const auto& s : window_) sums.add(s);
  return sums;
}

std::vector<std::pair<std::string, double>> TrainingCalibration::stats() const {
  if (options_.every <= 0) return {};
  const CalibrationSums s = window_sums();
  const double nan = std::nan("");
  const auto ratio = [nan](double a, double b) { return b > 0 ? a / b : nan; };
  return {{"critic/calibration_error", s.error()},
          {"critic/below_q05", ratio(s.below_q05, s.samples)},
          {"critic/below_q01", ratio(s.below_q01, s.samples)},
          {"critic/terminal_below_q05", ratio(s.terminal_below_q05, s.terminal_samples)},
          {"critic/terminal_below_q01", ratio(s.terminal_below_q01, s.terminal_samples)},
          {"critic/resolved", s.samples},
          {"critic/terminal_resolved", s.terminal_samples},
          {"critic/seconds", last_seconds_}};
}

void TrainingCalibration::save(torch::serialize::OutputArchive& archive) const {
  // one row per window iteration: the N level sums, then the six scalars
  const int64_t n = num_quantiles_;
  auto rows = torch::zeros({static_cast<int64_t>(window_.size()), n + 6}, torch::kFloat64);
  for (int64_t k = 0; k < rows.size(0); ++k) {
    const auto& s = window_[k];
    auto* row = rows[k].data_ptr<double>();
    std::copy(s.below.begin(), s.below.end(), row);
    const double scalars[6] = {s.below_q05,          s.below_q01,          s.samples,
                               s.terminal_below_q05, s.terminal_below_q01, s.terminal_samples};
    std::copy(scalars, scalars + 6, row + n);
  }
  archive.write("calibration_window", rows);
}

void TrainingCalibration::load(torch::serialize::InputArchive& archive) {
  torch::Tensor rows;
  window_.clear();
  // absent in checkpoints written before it existed; another N: a changed critic, start anew
  if (!archive.try_read("calibration_window", rows)) return;
  const int64_t n = num_quantiles_;
  if (rows.dim() != 2 || rows.size(1) != n + 6) return;
  rows = rows.to(torch::kFloat64).contiguous();
  if (!torch::isfinite(rows).all().item<bool>() || (rows < 0).any().item<bool>()) {
    throw std::runtime_error("calibration_window: non-finite or negative sums");
  }
  for (int64_t k = 0; k < rows.size(0); ++k) {
    const double* row = rows[k].data_ptr<double>();
    CalibrationSums s(num_quantiles_);
    std::copy(row, row + n, s.below.begin());
    s.below_q05 = row[n], s.below_q01 = row[n + 1], s.samples = row[n + 2];
    s.terminal_below_q05 = row[n + 3], s.terminal_below_q01 = row[n + 4],
    s.terminal_samples = row[n + 5];
    window_.push_back(std::move(s));
  }
}

}  // namespace dppo
