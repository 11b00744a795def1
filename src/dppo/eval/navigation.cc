#include "dppo/eval/navigation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "dppo/checkpoint/checkpoint.h"
#include "dppo/play/route_driver.h"
#include "dppo/util/json.h"

namespace dppo {

namespace {

// of a share p of n trials (p may exceed 1 by rounding: 0 then)
double binomial_se(double p, int n) { return std::sqrt(std::max(0.0, p * (1 - p)) / n); }

struct TrialState {
  bool active = true, reached = false, fell = false;
  double time = 0;
};

void add_to_profile(RouteProfile& profile, double progress, double beta, double tail) {
  const size_t bin = static_cast<size_t>(std::max(0.0, progress) / profile.bin);
  if (bin >= profile.samples.size()) {
    profile.samples.resize(bin + 1, 0);
    profile.beta.resize(bin + 1, 0.0);
    profile.tail.resize(bin + 1, 0.0);
  }
  ++profile.samples[bin];
  profile.beta[bin] += beta;
  profile.tail[bin] += tail;
}

NavigationRow summarise(const PreparedRoute& p, const std::string& planner,
                        const std::vector<TrialState>& trials, const RouteDriver& driver,
                        RouteProfile profile) {
  NavigationRow row;
  row.route = p.route.source, row.planner = planner;
  row.trials = static_cast<int>(trials.size());
  row.time_limit = p.time_limit;
  double sum = 0, squares = 0;
  const double share = 1.0 / row.trials;
  for (size_t r = 0; r < trials.size(); ++r) {
    const auto& t = trials[r];
    const std::string& where = p.route.segments[driver.follower(r).segment()].name;
    if (t.reached) {
      row.reached += share, sum += t.time, squares += t.time * t.time;
    } else if (t.fell) {
      row.fell += share, row.falls_at[where] += share;
    } else {
      row.stopped += share, row.stops_at[where] += share;
    }
  }
  const double n = row.reached * row.trials;
  if (n > 0) {
    row.mean_time = sum / n;
    row.time_sd = std::sqrt(std::max(0.0, squares / n - row.mean_time * row.mean_time));
  }
  for (size_t b = 0; b < profile.samples.size(); ++b) {
    const double count = profile.samples[b];
    profile.beta[b] = count ? profile.beta[b] / count : std::nan("");
    profile.tail[b] = count ? profile.tail[b] / count : std::nan("");
  }
  row.profile = std::move(profile);
  for (const auto& segment : p.route.segments) row.segment_names.push_back(segment.name);
  row.segment_ends = p.route.segment_ends(p.start);
  return row;
}

// One route under one planner; nullopt when a stop request cut it (no row of partial trials).
std::optional<NavigationRow> run_cell(const NavigationOptions& options, const PreparedRoute& p,
                                      const PlannerSpec& spec) {
  SessionOptions session_options;
  session_options.checkpoint = options.checkpoint;
  session_options.scene = p.route.scene;
  session_options.seed = options.seed;
  session_options.world_overrides = options.world_overrides;
  session_options.stochastic = options.stochastic;
  session_options.threads = options.threads;
  session_options.fallen_hold = 2 * p.time_limit;  // the fallen stay down
  session_options.start_offsets =
      route_starts(p, options.trials, options.start_noise, options.seed);
  PlaySession session(session_options);
  const int n = session.robots();
  RouteDriver driver(p, options.follower, std::vector<PlannerSpec>(n, spec));
  std::vector<TrialState> trials(n);
  TeleopState state;
  state.betas.assign(n, neutral_beta(session.info().metric));
  state.commands.assign(n, {0.0, 0.0, 0.0});
  RouteProfile profile;
  for (int active = n; active > 0 && session.time() < p.time_limit;) {
    if (options.progress.stopped()) return std::nullopt;
    for (int r = 0; r < n; ++r) {
      if (!trials[r].active) continue;
      driver.drive(r, session, state);
      if (driver.done(r)) {
        trials[r] = {false, true, false, session.time()};
        --active;
        continue;
      }
      add_to_profile(profile, driver.follower(r).progress(), state.betas[r], driver.tail(r));
    }
    session.step(state);
    for (int r = 0; r < n; ++r) {
      if (trials[r].active && session.fallen(r))
        trials[r] = {false, false, true, session.time()}, --active;
    }
  }
  return summarise(p, spec.name, trials, driver, std::move(profile));
}

}  // namespace

std::vector<std::string> default_planners(RiskMetric metric) {
  std::vector<std::string> planners;
  for (double beta : risk_metric_info(metric).sweep_betas) {
    char spec[32];
    std::snprintf(spec, sizeof spec, "fixed:%g", beta);
    planners.push_back(spec);
  }
  planners.push_back("segments");
  planners.push_back("critic");
  return planners;
}

std::vector<NavigationRow> navigation_experiment(const NavigationOptions& options) {
  if (options.trials <= 0) throw std::invalid_argument("navigate: --trials must be > 0");
  const TrainConfig config = load_policy(options.checkpoint).config;
  std::vector<PreparedRoute> routes;
  for (const auto& path : options.routes)
    routes.push_back(prepare_route(path, config, options.seed));
  if (routes.empty()) throw std::invalid_argument("navigate: no route given (--route FILE)");
  std::vector<PlannerSpec> specs;
  for (const auto& name :
       options.planners.empty() ? default_planners(config.risk.metric) : options.planners) {
    specs.push_back(parse_planner(name, config.risk.metric, config.risk.range()));
  }
  const int total = static_cast<int>(routes.size() * specs.size());
  std::vector<NavigationRow> rows;
  for (const auto& route : routes) {
    for (const auto& spec : specs) {
      auto row = options.progress.stopped() ? std::nullopt : run_cell(options, route, spec);
      if (!row) return rows;
      rows.push_back(std::move(*row));
      options.progress.done(static_cast<int>(rows.size()), total);
    }
  }
  return rows;
}

std::string format_navigation(const std::vector<NavigationRow>& rows) {
  std::ostringstream out;
  out << "route                      planner            trials reached  +-se    fell stopped  "
         "time s  +-sd  where it failed\n";
  char line[192];
  for (const auto& r : rows) {
    const double se = binomial_se(r.reached, r.trials);
    std::snprintf(line, sizeof line, "%-26s %-18s %6d %7.3f %5.3f %7.3f %7.3f %7.2f %5.2f  ",
                  r.route.c_str(), r.planner.c_str(), r.trials, r.reached, se, r.fell, r.stopped,
                  r.mean_time, r.time_sd);
    out << line;
    for (const auto& [name, share] : r.falls_at) out << "fell@" << name << " " << share << " ";
    for (const auto& [name, share] : r.stops_at) out << "stopped@" << name << " " << share << " ";
    out << "\n";
  }
  return out.str();
}

std::string navigation_json(const std::vector<NavigationRow>& rows, const std::string& checkpoint) {
  Json all = Json::array();
  const auto finite_or_null = [](const std::vector<double>& values) {
    Json list = Json::array();
    for (double v : values) list.push_back(std::isfinite(v) ? Json(v) : Json(nullptr));
    return list;
  };
  for (const auto& r : rows) {
    all.push_back({{"route", r.route},
                   {"planner", r.planner},
                   {"trials", r.trials},
                   {"reached", r.reached},
                   {"reached_se", binomial_se(r.reached, r.trials)},
                   {"fell", r.fell},
                   {"stopped", r.stopped},
                   {"mean_time_s", r.mean_time},
                   {"time_sd_s", r.time_sd},
                   {"time_limit_s", r.time_limit},
                   {"falls_at", r.falls_at},
                   {"stops_at", r.stops_at},
                   {"segments", r.segment_names},
                   {"segment_ends_m", r.segment_ends},
                   {"profile",
                    {{"bin_m", r.profile.bin},
                     {"beta", finite_or_null(r.profile.beta)},
                     {"tail_cvar", kTraceAlpha},
                     {"tail", finite_or_null(r.profile.tail)},
                     {"samples", r.profile.samples}}}});
  }
  return json_text(Json{{"checkpoint", checkpoint}, {"rows", all}});
}

}  // namespace dppo
