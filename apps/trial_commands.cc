// `dppo stepup`, `dppo course` and `dppo navigate`: commanded trials on a trained locomotion
// policy (the paper's step-up experiment and obstacle course, and routes with a beta planner).
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.h"
#include "dppo/eval/navigation.h"
#include "dppo/eval/obstacle_course.h"
#include "dppo/eval/risk_sweep.h"
#include "dppo/eval/step_up.h"
#include "dppo/util/files.h"

namespace dppo::cli {

namespace {

std::atomic<bool> g_stop_cells{false};

void on_stop_signal(int) {
  // first Ctrl-C / SIGTERM: finish the cell in progress and keep the finished rows; second: the
  // default action
  g_stop_cells = true;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

std::string duration_text(double seconds) {
  char text[32];
  const long s = std::lround(seconds);
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, s / 60 % 60);
  } else {
    std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  }
  return text;
}

// How many cells of a command ran: an interrupted command's rows are partial.
struct CellCount {
  int done = 0, total = -1;
};

// The stop request on Ctrl-C / SIGTERM and, on a terminal, a progress line (cells done, ETA).
CellProgress cell_progress(const std::shared_ptr<CellCount>& count) {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  CellProgress progress;
  progress.stop = &g_stop_cells;
  const bool terminal = isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  progress.on_done = [count, terminal, start](int done, int total) {
    *count = {done, total};
    if (!terminal) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "\r%d of %d cells, %s, ETA %s   %s", done, total,
                 duration_text(elapsed).c_str(),
                 duration_text(elapsed / done * (total - done)).c_str(), done == total ? "\n" : "");
  };
  return progress;
}

// The header of a trial table: the checkpoint, its iteration, the sign convention and what the
// columns count.
void print_trial_header(const std::string& checkpoint, const std::string& legend) {
  const LoadedPolicy loaded = load_policy(checkpoint);
  std::cout << checkpoint << ": " << algorithm_name(loaded.config) << " on " << loaded.config.task
            << ", iteration " << loaded.state.iteration << "; "
            << sign_convention(loaded.config.risk.metric) << "\n"
            << legend << std::endl;  // flushed: a watcher of the output knows the trials began
}

constexpr const char* kTrialLegend =
    "refusal: never engaged the obstacle and did not fall; failure: engaged it or fell without "
    "getting across; success: across before any fall; fell: the share that fell (part of the "
    "failures); time: s to success";

// Prints the finished rows and writes them to `out`; a command stopped before its last cell
// writes OUT.partial instead (never mistaken for a complete table) and exits 130.
int keep_rows(const CellCount& count, const std::string& table, const std::string& json,
              const std::string& out) {
  std::cout << table;
  const bool partial = count.total < 0 || count.done < count.total;
  const std::string file = partial ? out + ".partial" : out;
  if (!out.empty()) write_file_atomically(file, json);
  if (!partial) return 0;
  std::cerr << "interrupted after " << count.done << " of "
            << (count.total < 0 ? std::string("?") : std::to_string(count.total))
            << " cells: the finished rows are above" << (out.empty() ? "" : " and in " + file)
            << "\n";
  return 130;
}

// The options both commands share, written into `betas`, `trials`, `speed`, `seed` and `out`.
template <typename Options>
void add_trial_options(CLI::App& command, Options& options, std::string& out) {
  command
      .add_option("--betas", options.betas,
                  "comma-separated betas (default: the metric's, e.g. wang -1.5,-0.5,0,0.5,1.5)")
      ->delimiter(',');
  command.add_option("--trials", options.trials, "robots per cell")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command.add_option("--speed", options.speed, "m/s forward command")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command.add_option("--seed", options.seed, "seed of the start positions")->capture_default_str();
  add_threads_option(command, options.threads);
  command.add_option("--out", out, "also write the table as JSON to this file");
  command.add_flag("--stochastic", options.stochastic,
                   "draw the actions as in training instead of taking the mean (the default)");
  add_extrapolation_flag(command, options.allow_extrapolation);
  add_world_overrides(command, options.world_overrides);
}

}  // namespace

void add_step_up_command(CLI::App& app) {
  auto* command = app.add_subcommand(
      "stepup",
      "The paper's step-up experiment in simulation: robots commanded at a single step, counted "
      "as refusals, failures and successes per step height and beta (Table IV).");
  auto source = std::make_shared<CheckpointOptions>();
  auto options = std::make_shared<StepUpOptions>();
  auto out = std::make_shared<std::string>();
  source->add_to(*command);
  command->add_option("--heights", options->heights, "comma-separated step heights in m")
      ->delimiter(',')
      ->capture_default_str();
  command->add_option("--duration", options->duration, "s per trial")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  add_trial_options(*command, *options, *out);
  command->callback([source, options, out] {
    run_command([&] {
      StepUpOptions o = *options;
      o.checkpoint = source->path();
      const auto count = std::make_shared<CellCount>();
      o.progress = cell_progress(count);
      print_trial_header(o.checkpoint, kTrialLegend);
      const auto rows = step_up_experiment(o);
      return keep_rows(*count, format_step_up(rows), step_up_json(rows), *out);
    });
  });
}

void add_course_command(CLI::App& app) {
  auto* command = app.add_subcommand(
      "course",
      "The paper's obstacle course (Figure 6) measured: robots sent along each route (stairs_down, "
      "barrier, ramp, pit) under a forward command, counted as refusals, failures and successes "
      "per route and beta.");
  auto source = std::make_shared<CheckpointOptions>();
  auto options = std::make_shared<CourseOptions>();
  auto out = std::make_shared<std::string>();
  source->add_to(*command);
  command->add_option("--routes", options->routes, "comma-separated routes (default: all)")
      ->delimiter(',');
  add_trial_options(*command, *options, *out);
  command->callback([source, options, out] {
    run_command([&] {
      CourseOptions o = *options;
      o.checkpoint = source->path();
      const auto count = std::make_shared<CellCount>();
      o.progress = cell_progress(count);
      print_trial_header(o.checkpoint, kTrialLegend);
      const auto rows = course_experiment(o);
      return keep_rows(*count, format_course(rows), course_json(rows), *out);
    });
  });
}

void add_navigate_command(CLI::App& app) {
  auto* command = app.add_subcommand(
      "navigate",
      "Risk-aware navigation: robots sent along route files by a waypoint follower while a "
      "planner sets beta (fixed:BETA, segments: the route's plan, critic: from the critic's "
      "lower tail), counted as reached, fell and stopped per route and planner.");
  auto source = std::make_shared<CheckpointOptions>();
  auto options = std::make_shared<NavigationOptions>();
  auto out = std::make_shared<std::string>();
  source->add_to(*command);
  command->add_option("--route", options->routes, "a route file (TOML; repeatable)")->required();
  command->add_option("--planner", options->planners,
                      "a planner: fixed:BETA | segments | critic[:key=value,...] (repeatable; "
                      "default: fixed at the metric's sweep betas, segments and critic)");
  command->add_option("--trials", options->trials, "robots per route and planner")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command
      ->add_option("--start-noise", options->start_noise,
                   "m of uniform noise on the start (x, y; a third of it in rad on the yaw)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_option("--seed", options->seed, "seed of the start positions")
      ->capture_default_str();
  add_threads_option(*command, options->threads);
  command->add_option("--out", *out, "also write the table as JSON to this file");
  command->add_flag("--stochastic", options->stochastic,
                    "draw the actions as in training instead of taking the mean (the default)");
  add_world_overrides(*command, options->world_overrides);
  command->callback([source, options, out] {
    run_command([&] {
      NavigationOptions o = *options;
      o.checkpoint = source->path();
      const auto count = std::make_shared<CellCount>();
      o.progress = cell_progress(count);
      print_trial_header(o.checkpoint,
                         "reached: at the goal within the time limit, no fall (+-se: binomial "
                         "standard error); stopped: neither reached nor fell (a refusal on the "
                         "segment named); time: s to the goal over those that reached it");
      const auto rows = navigation_experiment(o);
      return keep_rows(*count, format_navigation(rows), navigation_json(rows, o.checkpoint), *out);
    });
  });
}

}  // namespace dppo::cli
