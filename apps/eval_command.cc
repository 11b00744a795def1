#include <torch/torch.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "dppo/config/config_file.h"
#include "dppo/eval/risk_sweep.h"

namespace dppo::cli {

namespace {

struct EvalArgs {
  CheckpointOptions source;
  std::vector<double> betas;
  int episodes = 500;
  uint64_t seed = kEvaluationSeed;
  std::string out;
  int threads = 0;
  bool stochastic = false;
  bool allow_extrapolation = false;
  std::vector<std::string> overrides;
};

int run_eval(const EvalArgs& args) {
  const std::filesystem::path path = args.source.path();
  auto loaded = load_for_evaluation(path, args.overrides, args.threads);
  const RiskMetric metric = loaded.config.risk.metric;
  const auto betas = args.betas.empty() ? default_sweep_betas(loaded.config) : args.betas;
  for (double b : betas) {
    check_policy_beta(metric, loaded.config.risk.range(), b, args.allow_extrapolation);
  }
  std::cout << policy_header(path.string(), loaded) << "\nevaluation seed " << args.seed
            << std::endl;
  const auto count = std::make_shared<CellCount>();
  const auto rows =
      risk_sweep(loaded, betas, args.episodes, args.seed, args.stochastic, cell_progress(count));
  return keep_rows(*count, format_table(rows), to_json(rows), args.out);
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto* command = app.add_subcommand(
      "eval",
      "Evaluate a trained policy deterministically at fixed beta values (risk sweep): mean "
      "return, fall rate and task metrics, one episode per env.");
  auto args = std::make_shared<EvalArgs>();
  args->source.add_to(*command);
  command
      ->add_option("--betas", args->betas,
                   "comma-separated betas (default: wang -1.5,-0.5,0,0.5,1.5; cvar 0.1,0.5,1)")
      ->delimiter(',')
      ->check(beta_value());
  command->add_option("--episodes", args->episodes, "episodes per beta")
      ->check(in_range(1, 1e6))
      ->capture_default_str();
  command->add_option("--seed", args->seed, "seed of the evaluation episodes")
      ->check(seed_value())
      ->capture_default_str();
  command->add_option("--out", args->out, "also write the table as JSON to this file");
  command->add_option("--threads", args->threads, "threads for env stepping and LibTorch")
      ->check(in_range(0, kMaxThreads));
  command->add_flag("--stochastic", args->stochastic,
                    "draw the actions as in training instead of taking the mean (the default, "
                    "and the paper's evaluation)");
  add_extrapolation_flag(*command, args->allow_extrapolation);
  command
      ->add_option("--set", args->overrides,
                   "override a key of the run's config for evaluation, e.g. a task parameter")
      ->take_all();
  command->callback([args] { run_command([&] { return run_eval(*args); }); });
}

}  // namespace dppo::cli
