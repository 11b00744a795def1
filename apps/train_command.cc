#include <torch/torch.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "commands.h"
#include "dppo/eval/risk_sweep.h"
#include "dppo/runner/checkpoint.h"
#include "dppo/runner/trainer.h"
#include "dppo/util/files.h"

namespace dppo::cli {

namespace {

std::atomic<bool> g_stop_requested{false};

void on_signal(int) {
  // first Ctrl-C / SIGTERM: finish the current step and exit with the last checkpoint; second:
  // the default action
  g_stop_requested = true;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

struct TrainArgs {
  ConfigOptions config;
  std::string out;
  bool resume = false;
  int eval_episodes = 0;
};

int run_train(const TrainArgs& args) {
  const std::filesystem::path dir(args.out);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const bool has_run = std::filesystem::exists(dir / "latest.pt");
  if (args.resume && !has_run) {
    throw std::runtime_error(args.out + ": no latest.pt to resume from");
  }
  if (!args.resume && has_run) {
    throw std::runtime_error(args.out +
                             " already holds a run: pass --resume to continue it, or "
                             "choose another --out");
  }
  // a resumed run starts from its own saved config; --config / --set may extend it
  const TrainConfig config = args.config.resolve(args.resume ? (dir / "config.toml").string() : "");
  std::cout << "training " << config.task << " (" << algorithm_name(config) << ", "
            << sign_convention(config.risk.metric) << ") into " << args.out << "\n";
  const TrainResult result = train(config, {dir, args.resume, &g_stop_requested, true});
  if (result.interrupted) {
    std::cout << "interrupted: " << (dir / "latest.pt").string() << " holds iteration "
              << result.iterations << "; continue with --resume\n";
    return 130;
  }
  std::cout << "done: " << result.iterations << " iterations, checkpoint "
            << (dir / "latest.pt").string() << "\n";
  if (args.eval_episodes > 0) {
    auto loaded = load_policy(dir / "latest.pt");
    const auto rows =
        risk_sweep(loaded, default_sweep_betas(config), args.eval_episodes, config.seed + 1000);
    std::cout << format_table(rows);
    write_file_atomically(dir / "risk_table.json", to_json(rows));
    std::cout << "table: " << (dir / "risk_table.json").string() << "\n";
  }
  return 0;
}

}  // namespace

void add_train_command(CLI::App& app) {
  auto* command = app.add_subcommand(
      "train",
      "Train a policy. Writes DIR/config.toml, DIR/metrics.jsonl, DIR/latest.pt (every "
      "iteration) and DIR/checkpoint_<it>.pt. Ctrl-C stops cleanly; --resume continues.");
  auto args = std::make_shared<TrainArgs>();
  args->config.add_to(*command);
  command->add_option("--out", args->out, "run directory")->required();
  command->add_flag("--resume", args->resume, "continue the run in --out from its latest.pt");
  command->add_option("--eval-episodes", args->eval_episodes,
                      "after training, print the risk-sweep table over this many episodes "
                      "per beta and write it to DIR/risk_table.json (0 = skip)");
  command->callback([args] { run_command([&] { return run_train(*args); }); });
}

}  // namespace dppo::cli
