#include <torch/torch.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "dppo/checkpoint/checkpoint.h"
#include "dppo/config/config_file.h"
#include "dppo/distributed/collective.h"
#include "dppo/eval/risk_sweep.h"
#include "dppo/runner/trainer.h"
#include "dppo/util/files.h"
#include "launch_ranks.h"

namespace dppo::cli {

namespace {

struct TrainArgs {
  ConfigOptions config;
  std::string out;
  bool resume = false;
  std::string start_from;
  int eval_episodes = 0;
  int nproc = 1;
  double timeout_s = 120;
};

// The config without what may differ between ranks (threads follow each machine's cores).
std::string shared_part(TrainConfig config) {
  config.env.num_threads = config.runner.torch_threads = 0;
  return to_toml(config);
}

std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream in_a(a), in_b(b);
  std::string line_a, line_b;
  while (true) {
    const bool more_a = static_cast<bool>(std::getline(in_a, line_a));
    const bool more_b = static_cast<bool>(std::getline(in_b, line_b));
    if (!more_a && !more_b) return "";
    if (!more_a || !more_b || line_a != line_b) {
      return "'" + (more_b ? line_b : "") + "' where rank 0 has '" + (more_a ? line_a : "") + "'";
    }
  }
}

// Rank 0's config is the run's. A rank that resolved its own (not resuming) must have the same,
// but for its threads; a resuming rank > 0 takes rank 0's, with its own --threads.
TrainConfig agree_on_config(Collective& collective, const TrainConfig& own, bool has_own,
                            int threads) {
  const std::string truth = collective.broadcast(collective.rank() == 0 ? to_toml(own) : "");
  TrainConfig config;
  apply_config_text(config, truth, "rank 0's config");
  const std::string difference =
      has_own ? first_difference(shared_part(config), shared_part(own)) : "";
  if (collective.any(!difference.empty())) {
    throw std::runtime_error(
        difference.empty()
            ? "another rank's config differs from rank 0's (its message names the key)"
            : "rank " + std::to_string(collective.rank()) +
                  "'s config differs from rank 0's: " + difference);
  }
  if (has_own) {
    config.env.num_threads = own.env.num_threads;
    config.runner.torch_threads = own.runner.torch_threads;
  } else if (threads > 0) {
    config.env.num_threads = config.runner.torch_threads = threads;
  }
  validate(config);
  return config;
}

int run_train(const TrainArgs& args) {
  if (args.nproc > 1) return launch_local_ranks(args.nproc);
  const std::filesystem::path dir(args.out);
  // first Ctrl-C / SIGTERM: finish the current step and exit with the last checkpoint
  const std::atomic<bool>* stop = stop_on_signals();
  const auto collective = std::make_shared<Collective>(
      world_from_environment(),
      std::chrono::milliseconds(static_cast<int64_t>(args.timeout_s * 1000)));
  const bool leader = collective->rank() == 0;
  const bool has_run = std::filesystem::exists(dir / "latest.pt");
  if (leader && args.resume && !has_run) {
    throw std::runtime_error(args.out + ": no latest.pt to resume from");
  }
  if (leader && !args.resume && has_run) {
    throw std::runtime_error(args.out +
                             " already holds a run: pass --resume to continue it, or "
                             "choose another --out");
  }
  // a resumed run starts from its own saved config, a run started from another's checkpoint
  // from that one's; --config / --set may extend it
  const bool restores = args.resume || !args.start_from.empty();
  const bool has_own = leader || !restores;
  TrainConfig config;
  if (has_own && !args.start_from.empty()) {
    config = args.config.resolve(checkpoint_config(args.start_from));
  } else if (has_own) {
    config = args.config.resolve(args.resume ? read_saved_config((dir / "config.toml").string())
                                             : TrainConfig{});
  }
  if (!collective->alone()) {
    config = agree_on_config(*collective, config, has_own, args.config.threads);
  }
  if (leader) {
    std::cout << "training " << config.task << " (" << algorithm_name(config) << ", "
              << sign_convention(config.risk.metric) << ") into " << args.out;
    if (!collective->alone()) std::cout << " on " << collective->size() << " ranks";
    std::cout << "\n";
  }
  const TrainOptions options{dir, args.resume, stop, leader, collective, args.start_from};
  const TrainResult result = train(config, options);
  if (!collective->alone()) {
    std::printf("rank %d: %lld iterations, parameters fingerprint %016llx\n", collective->rank(),
                static_cast<long long>(result.iterations),
                static_cast<unsigned long long>(result.fingerprint));
    if (!leader) return result.interrupted ? 130 : 0;
  }
  if (result.interrupted) {
    std::cout << "interrupted: " << (dir / "latest.pt").string() << " holds iteration "
              << result.iterations << "; continue with --resume\n";
    return 130;
  }
  std::cout << "done: " << result.iterations << " iterations, checkpoint "
            << (dir / "latest.pt").string() << "\n";
  if (args.eval_episodes > 0) {
    auto loaded = load_policy(dir / "latest.pt");
    // dppo eval's protocol: the same table as `dppo eval --episodes N` of the checkpoint
    const auto rows =
        risk_sweep(loaded, default_sweep_betas(config), args.eval_episodes, kEvaluationSeed);
    std::cout << "evaluation seed " << kEvaluationSeed << "\n" << format_table(rows);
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
  auto* resume =
      command->add_flag("--resume", args->resume, "continue the run in --out from its latest.pt");
  command
      ->add_option("--start-from", args->start_from,
                   "a new run that continues another run's checkpoint under a changed config "
                   "(a fine-tune): its config (--config / --set change it), policy weights (a "
                   "critic that now sees beta starts with a zero weight on it), iteration count "
                   "and curriculum, with a fresh optimiser; runner.iterations counts the start's "
                   "iterations too")
      ->check(CLI::ExistingFile)
      ->excludes(resume);
  command
      ->add_option("--nproc", args->nproc,
                   "start N local ranks of one data-parallel run (each with its own envs and "
                   "--threads); for several machines set RANK, WORLD_SIZE, MASTER_ADDR, "
                   "MASTER_PORT as for torchrun (docs/user_guide.md, 'Training on several "
                   "processes and machines')")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  command
      ->add_option("--timeout", args->timeout_s,
                   "seconds a rank waits for the others in a collective before it names the "
                   "lost rank and exits")
      ->check(in_range(0, 86400, true))
      ->capture_default_str();
  command
      ->add_option(
          "--eval-episodes", args->eval_episodes,
          "after training, print the risk-sweep table over this many episodes "
          "per beta and write it to DIR/risk_table.json (0 = skip): dppo eval's protocol and "
          "seed, the same table as `dppo eval --episodes N` of the checkpoint")
      ->check(in_range(0, 1e6))
      ->capture_default_str();
  command->callback([args] { run_command([&] { return run_train(*args); }); });
}

}  // namespace dppo::cli
