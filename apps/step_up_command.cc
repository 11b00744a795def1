// `dppo stepup`: the paper's step-up experiment on a trained locomotion policy.
#include <iostream>
#include <memory>

#include "commands.h"
#include "dppo/eval/step_up.h"
#include "dppo/util/files.h"

namespace dppo::cli {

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
  command
      ->add_option("--betas", options->betas,
                   "comma-separated betas (default: the metric's, e.g. wang -1.5,-0.5,0,0.5,1.5)")
      ->delimiter(',');
  command->add_option("--trials", options->trials, "robots per height and beta")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--speed", options->speed, "m/s forward command")->capture_default_str();
  command->add_option("--duration", options->duration, "s per trial")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--seed", options->seed, "seed of the start positions");
  command->add_option("--out", *out, "also write the table as JSON to this file");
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

}  // namespace dppo::cli
