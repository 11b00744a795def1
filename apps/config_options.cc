#include <torch/torch.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <vector>

#include "commands.h"
#include "dppo/config/config_file.h"
#include "dppo/config/task_registry.h"
#include "dppo/eval/risk_sweep.h"
#include "dppo/util/join.h"
#include "dppo/util/threads.h"

namespace dppo::cli {

void ConfigOptions::add_to(CLI::App& command) {
  command.add_option("--task", task,
                     "task to use (" + join(task_names()) + "); overrides the config's task");
  command
      .add_option("--config", config_files,
                  "TOML config file (see `dppo config`), or several applied in order (e.g. "
                  "--config configs/locomotion_rough.toml --config configs/methods/ppo.toml). "
                  "The tested recipes are configs/*.toml; without one, the built-in defaults")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  command.add_option("--set", overrides, "override one key, e.g. --set ppo.learning_rate=3e-4")
      ->take_all();
  command
      .add_option("--threads", threads,
                  "threads for env stepping and LibTorch (sets env.num_threads and "
                  "runner.torch_threads)")
      ->check(in_range(0, kMaxThreads));
}

TrainConfig ConfigOptions::resolve(const std::string& base_file) const {
  TrainConfig config;
  if (!base_file.empty()) apply_config_file(config, base_file);
  return resolve(std::move(config));
}

TrainConfig ConfigOptions::resolve(TrainConfig config) const {
  for (const auto& file : config_files) apply_config_file(config, file);
  for (const auto& o : overrides) apply_override(config, o);
  if (!task.empty()) config.task = task;
  check_task(config.task);
  if (threads > 0) config.env.num_threads = config.runner.torch_threads = threads;
  validate(config);
  return config;
}

void CheckpointOptions::add_to(CLI::App& command) {
  command.add_option("--checkpoint", checkpoint, "checkpoint file (.pt)");
  command.add_option("--run", run, "run directory (uses DIR/latest.pt)");
  command
      .add_option("--iteration", iteration,
                  "with --run: DIR/checkpoint_N.pt, the numbered checkpoint of iteration N")
      ->check(in_range(0, 1e9));
}

std::string CheckpointOptions::path() const {
  if (checkpoint.empty() == run.empty()) {
    throw std::runtime_error("give exactly one of --checkpoint FILE or --run DIR");
  }
  if (iteration < 0) return checkpoint.empty() ? run + "/latest.pt" : checkpoint;
  if (run.empty()) throw std::runtime_error("--iteration goes with --run DIR");
  const std::string path = run + "/checkpoint_" + std::to_string(iteration) + ".pt";
  if (std::filesystem::exists(path)) return path;
  std::vector<long> kept;  // the numbered checkpoints the run has, to name them
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(run, error)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("checkpoint_") && name.ends_with(".pt")) {
      try {
        kept.push_back(std::stol(name.substr(11, name.size() - 14)));
      } catch (const std::exception&) {
      }
    }
  }
  std::sort(kept.begin(), kept.end());
  std::string list;
  for (long k : kept) list += (list.empty() ? "" : ", ") + std::to_string(k);
  throw std::runtime_error(path + ": not found (the run's numbered checkpoints: " +
                           (list.empty() ? std::string("none") : list) + ")");
}

void add_world_overrides(CLI::App& command, std::vector<std::string>& overrides) {
  command
      .add_option("--set", overrides,
                  "override a key of the checkpoint's config for the simulated world, e.g. --set "
                  "locomotion.control.torque_limit=60 (the policy is unchanged)")
      ->take_all();
}

namespace {

std::atomic<bool> g_stop_requested{false};

void on_stop_signal(int) {
  g_stop_requested = true;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

}  // namespace

const std::atomic<bool>* stop_on_signals() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  return &g_stop_requested;
}

std::string policy_header(const std::string& path, const LoadedPolicy& loaded) {
  return path + ": " + algorithm_name(loaded.config) + " on " + loaded.config.task +
         ", iteration " + std::to_string(loaded.state.iteration) + "; " +
         sign_convention(loaded.config.risk.metric);
}

void add_threads_option(CLI::App& command, int& threads) {
  command
      .add_option("--threads", threads,
                  "threads stepping the robots (1: one, 0: every core); the results do not depend "
                  "on it")
      ->check(in_range(0, kMaxThreads))
      ->capture_default_str();
}

void add_extrapolation_flag(CLI::App& command, bool& allow) {
  command.add_flag("--allow-extrapolation", allow,
                   "run betas outside the range the policy was trained on (refused by default)");
}

LoadedPolicy load_for_evaluation(const std::string& path, const std::vector<std::string>& overrides,
                                 int threads) {
  auto loaded = load_policy(path);
  for (const auto& o : overrides) {
    check_world_override(o, loaded.config.task);
    apply_override(loaded.config, o);
  }
  validate(loaded.config);
  if (threads > 0) loaded.config.env.num_threads = loaded.config.runner.torch_threads = threads;
  torch::set_num_threads(resolve_threads(loaded.config.runner.torch_threads));
  return loaded;
}

void run_command(const std::function<int()>& body) {
  int rc = 0;
  try {
    rc = body();
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    rc = 1;
  }
  if (rc) throw CLI::RuntimeError(rc);
}

}  // namespace dppo::cli
