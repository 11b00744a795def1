// `dppo stepup`, `dppo course` and `dppo navigate`: commanded trials on a trained locomotion
// policy (the paper's step-up experiment and obstacle course, and routes with a beta planner).
#include <iostream>
#include <memory>

#include "commands.h"
#include "dppo/eval/navigation.h"
#include "dppo/eval/quadruped/obstacle_course.h"
#include "dppo/eval/quadruped/step_up.h"
#include "dppo/eval/risk_sweep.h"

namespace dppo::cli {

namespace {

constexpr const char* kTrialLegend =
    "refusal: never engaged the obstacle and did not fall; failure: engaged it or fell without "
    "getting across; success: across before any fall; fell: the share that fell (part of the "
    "failures); time: s to success";

// What stepup, course and navigate do: the header (the policy and the legend, flushed so that a
// watcher of the output knows the trials began), the cells with progress and a stop, the rows.
template <typename Options, typename Experiment, typename Format, typename ToJson>
int run_cells(Options options, const std::string& checkpoint, const std::string& legend,
              const std::string& out, Experiment experiment, Format format, ToJson to_json) {
  options.checkpoint = checkpoint;
  const auto count = std::make_shared<CellCount>();
  options.progress = cell_progress(count);
  std::cout << policy_header(checkpoint, load_policy(checkpoint)) << "\n" << legend << std::endl;
  const auto rows = experiment(options);
  return keep_rows(*count, format(rows), to_json(rows), out);
}

// The options both commands share (TrialOptions), and `out`.
void add_trial_options(CLI::App& command, TrialOptions& options, std::string& out) {
  command
      .add_option("--betas", options.betas,
                  "comma-separated betas (default: the metric's, e.g. wang -1.5,-0.5,0,0.5,1.5)")
      ->delimiter(',')
      ->check(beta_value());
  command.add_option("--trials", options.trials, "robots per cell")
      ->check(in_range(1, kMaxRobotsPerCell))
      ->capture_default_str();
  command.add_option("--speed", options.speed, "m/s forward command (training draws [-1, 1])")
      ->check(in_range(0, 3, true))
      ->capture_default_str();
  command.add_option("--seed", options.seed, "seed of the start positions")
      ->check(seed_value())
      ->capture_default_str();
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
      ->check(in_range(0, 1.5, true))
      ->capture_default_str();
  command->add_option("--duration", options->duration, "s per trial")
      ->check(in_range(0, kMaxTrialSeconds, true))
      ->capture_default_str();
  add_trial_options(*command, *options, *out);
  command->callback([source, options, out] {
    run_command([&] {
      return run_cells(*options, source->path(), kTrialLegend, *out, step_up_experiment,
                       format_step_up, step_up_json);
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
      return run_cells(*options, source->path(), kTrialLegend, *out, course_experiment,
                       format_course, course_json);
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
      ->check(in_range(1, kMaxRobotsPerCell))
      ->capture_default_str();
  command
      ->add_option("--start-noise", options->start_noise,
                   "m of uniform noise on the start (x, y; a third of it in rad on the yaw)")
      ->check(in_range(0, 2))
      ->capture_default_str();
  command->add_option("--seed", options->seed, "seed of the start positions")
      ->check(seed_value())
      ->capture_default_str();
  add_threads_option(*command, options->threads);
  command->add_option("--out", *out, "also write the table as JSON to this file");
  command->add_flag("--stochastic", options->stochastic,
                    "draw the actions as in training instead of taking the mean (the default)");
  add_world_overrides(*command, options->world_overrides);
  command->callback([source, options, out] {
    run_command([&] {
      const std::string checkpoint = source->path();
      return run_cells(
          *options, checkpoint,
          "reached: at the goal within the time limit, no fall (+-se: binomial standard error); "
          "stopped: neither reached nor fell (a refusal on the segment named); time: s to the "
          "goal over those that reached it",
          *out, navigation_experiment, format_navigation,
          [&](const auto& rows) { return navigation_json(rows, checkpoint); });
    });
  });
}

}  // namespace dppo::cli
