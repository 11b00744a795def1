#include "dppo/nav/planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dppo/util/parse_number.h"

namespace dppo {

namespace {

class FixedPlanner : public Planner {
 public:
  explicit FixedPlanner(double beta) : beta_(beta) {}
  double beta(const PlannerInput&) override { return beta_; }

 private:
  double beta_;
};

class SegmentsPlanner : public Planner {
 public:
  explicit SegmentsPlanner(double fallback) : fallback_(fallback) {}
  double beta(const PlannerInput& in) override { return in.segment_beta.value_or(fallback_); }

 private:
  double fallback_;
};

class CriticPlanner : public Planner {
 public:
  explicit CriticPlanner(const CriticRule& rule) : rule_(rule) {}

  double beta(const PlannerInput& in) override {
    const CriticRule& r = rule_;
    tail_ = in.quantiles && !in.quantiles->empty() ? lower_tail(*in.quantiles, r.alpha) : 1e9;
    if (in.progress > best_progress_ + r.stall_distance) {
      best_progress_ = in.progress, progress_time_ = in.time;
    }
    if (in.time < commit_until_) return mode("committed", r.seeking);
    if (!cautious_ && tail_ < r.threshold) cautious_ = true, progress_time_ = in.time;
    if (cautious_ && tail_ > r.threshold + r.hysteresis) cautious_ = false;
    if (!cautious_) return mode("clear", r.seeking);
    if (in.time - progress_time_ > r.stall_time) {  // caution has stopped the robot: try
      commit_until_ = in.time + r.commit_time;
      progress_time_ = commit_until_;
      return mode("committed", r.seeking);
    }
    return mode("cautious", r.averse);
  }

  std::string reason() const override {
    char text[96];
    std::snprintf(text, sizeof text, "%s (tail %.2f, threshold %.2f)", mode_, tail_,
                  rule_.threshold);
    return text;
  }

 private:
  double mode(const char* name, double beta) {
    mode_ = name;
    return beta;
  }

  CriticRule rule_;
  bool cautious_ = false;
  double tail_ = 0, best_progress_ = 0, progress_time_ = 0, commit_until_ = -1;
  const char* mode_ = "clear";
};

double parse_value(const std::string& spec, const std::string& text) {
  if (const auto value = parse_finite_number(text)) return *value;
  throw std::invalid_argument("planner '" + spec + "': '" + text + "' is not a number");
}

void set_rule_key(CriticRule& rule, const std::string& spec, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string key = assignment.substr(0, eq);
  if (eq == std::string::npos) {
    throw std::invalid_argument("planner '" + spec + "': expected key=value, got '" + assignment +
                                "'");
  }
  const double value = parse_value(spec, assignment.substr(eq + 1));
  double* fields[] = {&rule.alpha,  &rule.threshold,  &rule.hysteresis,     &rule.seeking,
                      &rule.averse, &rule.stall_time, &rule.stall_distance, &rule.commit_time};
  const char* names[] = {"alpha",  "threshold",  "hysteresis",     "seeking",
                         "averse", "stall_time", "stall_distance", "commit_time"};
  for (int k = 0; k < 8; ++k) {
    if (key == names[k]) {
      *fields[k] = value;
      return;
    }
  }
  throw std::invalid_argument("planner '" + spec + "': unknown key '" + key +
                              "' (expected alpha, threshold, hysteresis, seeking, averse, "
                              "stall_time, stall_distance, commit_time)");
}

void check_rule(const CriticRule& r, const std::string& spec) {
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument("planner '" + spec + "': " + what);
  };
  if (!(r.alpha > 0 && r.alpha <= 1)) fail("alpha must be in (0, 1]");
  if (r.hysteresis < 0) fail("hysteresis must be >= 0");
  if (r.stall_time <= 0 || r.commit_time < 0 || r.stall_distance < 0) {
    fail("stall_time must be > 0, commit_time and stall_distance >= 0");
  }
}

}  // namespace

double lower_tail(const std::vector<double>& quantiles, double alpha) {
  const size_t n = std::clamp<size_t>(
      static_cast<size_t>(std::ceil(alpha * static_cast<double>(quantiles.size()) - 1e-9)), 1,
      quantiles.size());
  double sum = 0;
  for (size_t k = 0; k < n; ++k) sum += quantiles[k];
  return sum / static_cast<double>(n);
}

PlannerSpec parse_planner(const std::string& spec, RiskMetric metric, BetaRange trained) {
  PlannerSpec p;
  p.name = spec;
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string arg = colon == std::string::npos ? "" : spec.substr(colon + 1);
  const auto check_beta = [&](double beta) {
    try {
      check_policy_beta(metric, trained, beta, false);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("planner '" + spec + "': " + e.what());
    }
  };
  if (kind == "fixed") {
    if (arg.empty()) throw std::invalid_argument("planner '" + spec + "': expected fixed:BETA");
    p.kind = PlannerSpec::Kind::kFixed, p.beta = parse_value(spec, arg);
    check_beta(p.beta);
  } else if (kind == "segments") {
    if (!arg.empty()) throw std::invalid_argument("planner '" + spec + "': takes no arguments");
    p.kind = PlannerSpec::Kind::kSegments, p.beta = neutral_beta(metric);
  } else if (kind == "critic") {
    p.kind = PlannerSpec::Kind::kCritic;
    for (size_t at = 0; !arg.empty() && at <= arg.size();) {
      const size_t comma = std::min(arg.find(',', at), arg.size());
      set_rule_key(p.rule, spec, arg.substr(at, comma - at));
      at = comma + 1;
    }
    check_rule(p.rule, spec);
    check_beta(p.rule.seeking);
    check_beta(p.rule.averse);
  } else {
    throw std::invalid_argument("unknown planner '" + spec +
                                "': expected fixed:BETA, segments or critic[:key=value,...]");
  }
  return p;
}

std::unique_ptr<Planner> make_planner(const PlannerSpec& spec) {
  switch (spec.kind) {
    case PlannerSpec::Kind::kFixed:
      return std::make_unique<FixedPlanner>(spec.beta);
    case PlannerSpec::Kind::kSegments:
      return std::make_unique<SegmentsPlanner>(spec.beta);
    case PlannerSpec::Kind::kCritic:
      return std::make_unique<CriticPlanner>(spec.rule);
  }
  return nullptr;
}

}  // namespace dppo
