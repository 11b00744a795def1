// `dppo stepup` and `dppo course`: commanded trials on a trained locomotion policy (the paper's
// step-up experiment and obstacle course), counted as refusals, failures and successes.
#include <iostream>
#include <memory>

#include "commands.h"
#include "dppo/eval/obstacle_course.h"
#include "dppo/eval/step_up.h"
#include "dppo/util/files.h"

namespace dppo::cli {

namespace {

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
  command.add_option("--seed", options.seed, "seed of the start positions");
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
      const auto rows = step_up_experiment(o);
      std::cout << format_step_up(rows);
      if (!out->empty()) write_file_atomically(*out, step_up_json(rows));
      return 0;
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
      const auto rows = course_experiment(o);
      std::cout << format_course(rows);
      if (!out->empty()) write_file_atomically(*out, course_json(rows));
      return 0;
    });
  });
}

}  // namespace dppo::cli
