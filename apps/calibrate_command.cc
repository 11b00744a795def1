// `dppo calibrate`: how well the critic's value distribution matches the realised returns.
#include <iostream>
#include <memory>

#include "commands.h"
#include "dppo/eval/calibration.h"

namespace dppo::cli {

namespace {

struct CalibrateArgs {
  CheckpointOptions source;
  CalibrationOptions options;
  std::string out;
  int threads = 0;
  std::vector<std::string> overrides;
};

int run_calibrate(const CalibrateArgs& args) {
  const std::string path = args.source.path();
  auto loaded = load_for_evaluation(path, args.overrides, args.threads);
  std::cout << policy_header(path, loaded) << std::endl;
  const auto count = std::make_shared<CellCount>();
  CalibrationOptions options = args.options;
  options.progress = cell_progress(count);
  const auto results = calibrate(loaded, options);
  return keep_rows(*count, format_calibration(results), calibration_json(loaded, results),
                   args.out);
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto* command = app.add_subcommand(
      "calibrate",
      "Calibration of the critic: from the states the deterministic policy visits at each beta, "
      "the share of realised discounted returns below each predicted quantile (tau for a "
      "calibrated critic), one calibration error per beta, and the critic's distribution at a "
      "few states of the first episode.");
  auto args = std::make_shared<CalibrateArgs>();
  args->source.add_to(*command);
  command->add_option("--betas", args->options.betas, "comma-separated betas (default: sweep)")
      ->delimiter(',')
      ->check(beta_value());
  command->add_option("--episodes", args->options.episodes, "episodes per beta")
      ->check(in_range(1, 1e6))
      ->capture_default_str();
  command->add_option("--seed", args->options.seed, "seed of the episodes")
      ->check(seed_value())
      ->capture_default_str();
  command
      ->add_option("--snapshot-steps", args->options.snapshot_steps,
                   "steps of the first episode at which to keep the critic's distribution")
      ->check(in_range(0, 1e6))
      ->delimiter(',');
  command->add_option("--out", args->out, "write rows and distributions as JSON to this file");
  add_extrapolation_flag(*command, args->options.allow_extrapolation);
  command->add_flag("--stochastic", args->options.stochastic,
                    "draw the actions as in training (the policy the critic was trained to "
                    "predict) instead of taking the mean (the default)");
  command->add_option("--threads", args->threads, "threads for env stepping and LibTorch")
      ->check(in_range(0, kMaxThreads));
  command->add_option("--set", args->overrides, "override a key of the run's config")->take_all();
  command->callback([args] { run_command([&] { return run_calibrate(*args); }); });
}

}  // namespace dppo::cli
