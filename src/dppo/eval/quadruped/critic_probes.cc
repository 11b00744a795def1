#include "dppo/eval/quadruped/critic_probes.h"

#include <algorithm>
#include <cmath>

#include "dppo/algo/value_calibration.h"

namespace dppo {

bool ProbeTrace::read(const std::string& name) const {
  return std::any_of(readings_.begin(), readings_.end(),
                     [&](const ProbeReading& r) { return r.name == name; });
}

void ProbeTrace::add_reading(const std::string& name, std::vector<double> quantiles) {
  std::sort(quantiles.begin(), quantiles.end());
  readings_.push_back({name, static_cast<int>(rewards_.size()), std::move(quantiles), {}});
}

void ProbeTrace::finish(double gamma, const std::vector<double>& end_quantiles) {
  for (auto& reading : readings_) {
    double g = 0, discount = 1;
    for (size_t k = reading.step; k < rewards_.size(); ++k, discount *= gamma) {
      g += discount * rewards_[k];
    }
    reading.realised.clear();
    if (end_quantiles.empty()) reading.realised.push_back(g);
    for (double z : end_quantiles) reading.realised.push_back(g + discount * z);
  }
}

namespace {

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * v.size()))];
}

std::vector<OutcomeTail> outcome_tails(const std::string& name,
                                       const std::vector<const ProbeTrace*>& traces) {
  std::vector<OutcomeTail> tails;
  for (const char* end : {"fell", "stopped", "succeeded"}) {
    OutcomeTail tail{end};
    for (const ProbeTrace* t : traces) {
      if (t->end != end) continue;
      for (const auto& r : t->readings()) {
        if (r.name != name) continue;
        const std::vector<float> q(r.quantiles.begin(), r.quantiles.end());
        const double w = 1.0 / r.realised.size();
        for (double g : r.realised) {
          tail.below_q05 += w * share_below(q, g, 0.05);
          tail.below_q25 += w * share_below(q, g, 0.25);
          tail.below_q50 += w * share_below(q, g, 0.50);
        }
        ++tail.trials;
      }
    }
    if (tail.trials == 0) continue;
    tail.below_q05 /= tail.trials, tail.below_q25 /= tail.trials, tail.below_q50 /= tail.trials;
    tails.push_back(tail);
  }
  return tails;
}

ProbeCalibration calibrate_one(const std::string& name,
                               const std::vector<const ProbeTrace*>& traces) {
  ProbeCalibration c;
  c.name = name;
  std::vector<double> realised;
  std::vector<double> observed;
  for (const ProbeTrace* t : traces) {
    for (const auto& r : t->readings()) {
      if (r.name != name) continue;
      const size_t n = r.quantiles.size();
      if (c.mean_quantiles.empty()) c.mean_quantiles.assign(n, 0), observed.assign(n, 0);
      // each trial weighs one, spread over its bootstrap continuations
      const double w = 1.0 / r.realised.size();
      double mean_realised = 0;
      for (double g : r.realised) {
        mean_realised += w * g;
        for (size_t i = 0; i < n; ++i) observed[i] += w * (g <= r.quantiles[i]);
      }
      for (size_t i = 0; i < n; ++i) c.mean_quantiles[i] += r.quantiles[i];
      realised.push_back(mean_realised);
      ++c.trials;
    }
  }
  if (c.trials == 0) return c;
  const size_t n = c.mean_quantiles.size();
  for (size_t i = 0; i < n; ++i) {
    c.mean_quantiles[i] /= c.trials;
    c.levels.push_back((i + 0.5) / n);
    c.observed.push_back(observed[i] / c.trials);
    c.error += std::abs(c.observed[i] - c.levels[i]) / n;
    c.mean_predicted += c.mean_quantiles[i] / n;
  }
  for (double g : realised) c.mean_realised += g / c.trials;
  c.realised_p05 = percentile(realised, 0.05), c.realised_p95 = percentile(realised, 0.95);
  c.by_outcome = outcome_tails(name, traces);
  return c;
}

}  // namespace

std::vector<ProbeCalibration> calibrate_probes(const std::vector<const ProbeTrace*>& traces) {
  std::vector<std::string> names;  // in the order the trials first read them
  for (const ProbeTrace* t : traces) {
    for (const auto& r : t->readings()) {
      if (std::find(names.begin(), names.end(), r.name) == names.end()) names.push_back(r.name);
    }
  }
  std::vector<ProbeCalibration> out;
  for (const auto& name : names) out.push_back(calibrate_one(name, traces));
  return out;
}

namespace {
Json outcomes(const std::vector<OutcomeTail>& tails) {
  Json all = Json::array();
  for (const auto& t : tails) {
    all.push_back({{"end", t.end},
                   {"trials", t.trials},
                   {"below_q05", t.below_q05},
                   {"below_q25", t.below_q25},
                   {"below_q50", t.below_q50}});
  }
  return all;
}
}  // namespace

Json probe_json(const std::vector<ProbeCalibration>& probes, bool with_levels) {
  Json all = Json::array();
  for (const auto& p : probes) {
    Json probe = {{"name", p.name}, {"trials", p.trials}, {"calibration_error", p.error}};
    if (with_levels) {
      probe["levels"] = p.levels;
      probe["observed"] = p.observed;
      probe["mean_quantiles"] = p.mean_quantiles;
    }
    probe["mean_predicted"] = p.mean_predicted;
    probe["mean_realised"] = p.mean_realised;
    probe["realised_p05"] = p.realised_p05;
    probe["realised_p95"] = p.realised_p95;
    probe["by_outcome"] = outcomes(p.by_outcome);
    all.push_back(probe);
  }
  return all;
}

}  // namespace dppo
