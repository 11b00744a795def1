#include "dppo/runner/trainer.h"

#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>

#include "dppo/algo/make_algorithm.h"
#include "dppo/config/config_file.h"
#include "dppo/runner/checkpoint.h"
#include "dppo/runner/env_tensors.h"
#include "dppo/runner/metrics_log.h"
#include "dppo/runner/run_lock.h"
#include "dppo/runner/tensorboard_writer.h"
#include "dppo/tasks/registry.h"
#include "dppo/util/files.h"

namespace dppo {

namespace {

using Clock = std::chrono::steady_clock;

class Loop {
 public:
  Loop(const TrainConfig& config, const TrainOptions& options)
      : config_(config),
        options_(options),
        env_(make_task(config, {}, config.env.num_envs)),
        algorithm_(make_algorithm(config, env_->spec(), env_->num_envs())) {}

  TrainResult run();

 private:
  bool stopping() const { return options_.stop_requested && options_.stop_requested->load(); }
  bool collect(std::vector<EpisodeRecord>& episodes);
  torch::Tensor observations() const {
    return view_rows(env_->obs(), env_->num_envs(), env_->spec().num_obs);
  }
  UpdateStats update();
  void save(const std::filesystem::path& path);
  void report(const std::vector<EpisodeRecord>& episodes, const UpdateStats& stats,
              double iteration_seconds, double update_seconds);

  TrainConfig config_;
  TrainOptions options_;
  std::unique_ptr<VecEnv> env_;
  std::unique_ptr<Algorithm> algorithm_;
  std::optional<MetricsLog> log_;  // opened once the resumed iteration is known
  std::optional<TensorBoardWriter> tensorboard_;
  TrainingState state_;
  double last_mean_return_ = 0;
};

// One rollout: the algorithm acts, the envs step, the algorithm records the outcome.
bool Loop::collect(std::vector<EpisodeRecord>& episodes) {
  torch::NoGradGuard no_grad;
  const int64_t n = env_->num_envs();
  for (int64_t t = 0; t < config_.runner.steps_per_env; ++t) {
    if (stopping()) return false;
    const auto actions = algorithm_->act(observations()).contiguous();
    env_->step({actions.data_ptr<float>(), static_cast<size_t>(actions.numel())});
    algorithm_->process_env_step({view_column(env_->rewards()), flags(env_->terminated()),
                                  flags(env_->timed_out()),
                                  view_rows(env_->final_obs(), n, env_->spec().num_obs)});
    for (auto& e : env_->take_finished_episodes()) episodes.push_back(std::move(e));
  }
  return true;
}

// The algorithm's update; a numerical failure stops the run before anything is saved, so the
// last checkpoint stays the last good state.
UpdateStats Loop::update() {
  try {
    return algorithm_->update(observations());
  } catch (const NumericalError& e) {
    const std::string kept = state_.iteration == 0
                                 ? "nothing was saved"
                                 : (options_.run_dir / "latest.pt").string() + " keeps iteration " +
                                       std::to_string(state_.iteration);
    throw NumericalError("iteration " + std::to_string(state_.iteration + 1) + ": " + e.what() +
                         "; " + kept);
  }
}

void Loop::save(const std::filesystem::path& path) {
  state_.env_state = env_->curriculum_state();
  save_checkpoint(path, config_, *algorithm_, state_);
}

TrainResult Loop::run() {
  const RunDirLock lock(options_.run_dir);
  // temporary files of writes a kill interrupted (the run directory is locked: none is live)
  for (const auto& entry : std::filesystem::directory_iterator(options_.run_dir)) {
    if (entry.path().extension() == ".tmp") std::filesystem::remove(entry.path());
  }
  const auto latest = options_.run_dir / "latest.pt";
  if (options_.resume) state_ = restore_checkpoint(latest, *algorithm_);
  write_file_atomically(options_.run_dir / "config.toml", to_toml(config_));
  // each iteration's metrics row is written before its checkpoint: rows a kill left beyond the
  // checkpoint are dropped, so the log holds iterations 1..k exactly once
  const auto metrics = options_.run_dir / "metrics.jsonl";
  if (options_.resume) {
    keep_rows_through(metrics, state_.iteration);
    keep_events_through(options_.run_dir, state_.iteration, state_.elapsed_seconds);
  }
  log_.emplace(metrics, options_.resume);
  if (config_.runner.tensorboard) tensorboard_.emplace(options_.run_dir);
  // a resumed run starts fresh episodes, seeded by where it resumes
  if (options_.resume && !state_.env_state.empty()) {
    env_->restore_curriculum_state(state_.env_state);
  }
  env_->reset(mix_seed(config_.seed, state_.iteration));
  env_->set_trained_steps(state_.total_steps / env_->num_envs());
  if (const auto summary = algorithm_->summary(); options_.print_progress && !summary.empty()) {
    std::printf("%s\n", summary.c_str());
  }
  TrainResult result;
  while (state_.iteration < config_.runner.iterations) {
    const auto start = Clock::now();
    std::vector<EpisodeRecord> episodes;
    if (!collect(episodes)) {
      result.interrupted = true;
      break;
    }
    const auto update_start = Clock::now();
    const UpdateStats stats = update();
    const auto end = Clock::now();
    ++state_.iteration;
    state_.total_steps += int64_t{config_.runner.steps_per_env} * env_->num_envs();
    const double seconds = std::chrono::duration<double>(end - start).count();
    state_.elapsed_seconds += seconds;
    report(episodes, stats, seconds, std::chrono::duration<double>(end - update_start).count());
    // the numbered checkpoint before latest.pt: a kill between them repeats the iteration
    const bool last = state_.iteration == config_.runner.iterations;
    if (state_.iteration % config_.runner.save_interval == 0 || last) {
      save(options_.run_dir / ("checkpoint_" + std::to_string(state_.iteration) + ".pt"));
    }
    save(latest);
    if (stopping()) {
      result.interrupted = true;
      break;
    }
  }
  result.iterations = state_.iteration;
  result.mean_return = last_mean_return_;
  return result;
}

void Loop::report(const std::vector<EpisodeRecord>& episodes, const UpdateStats& stats,
                  double iteration_seconds, double update_seconds) {
  const EpisodeSummary summary = summarize(episodes, env_->spec().episode_metrics.size());
  if (summary.episodes > 0) last_mean_return_ = summary.mean_return;
  // an iteration in which no episode ended has no episode statistics (null in metrics.jsonl)
  const auto seen = [&](double value) { return summary.episodes > 0 ? value : std::nan(""); };
  const auto samples =
      static_cast<double>(int64_t{config_.runner.steps_per_env} * env_->num_envs());
  const double steps_per_second = samples / iteration_seconds;
  MetricsRow row;
  row.add("iteration", state_.iteration)
      .add("total_steps", state_.total_steps)
      .add("elapsed_s", state_.elapsed_seconds)
      .add("steps_per_s", steps_per_second)
      .add("update_s", update_seconds)
      .add("episodes", summary.episodes)
      .add("mean_return", seen(summary.mean_return))
      .add("mean_length", seen(summary.mean_length))
      .add("termination_rate", seen(summary.termination_rate));
  for (const auto& [name, value] : stats) row.add(name, value);
  const auto& names = env_->spec().episode_metrics;
  for (size_t m = 0; m < names.size(); ++m) {
    row.add("episode/" + names[m], seen(summary.metrics[m]));
  }
  log_->write(row);
  if (tensorboard_) {
    tensorboard_->write(state_.iteration, row.fields());
    tensorboard_->write(static_cast<int64_t>(state_.elapsed_seconds),
                        {{"mean_return/time", seen(summary.mean_return)},
                         {"mean_length/time", seen(summary.mean_length)}});
  }
  if (!options_.print_progress) return;
  const double eta = (config_.runner.iterations - state_.iteration) * iteration_seconds;
  std::printf("it %5lld/%d | %7.0f steps/s | return %8.3f | len %6.1f",
              static_cast<long long>(state_.iteration), config_.runner.iterations, steps_per_second,
              seen(summary.mean_return), seen(summary.mean_length));
  for (const char* name : {"value_loss", "surrogate_loss", "critic_loss", "actor_loss", "entropy",
                           "learning_rate", "alpha"}) {
    const double value = stat(stats, name);
    if (!std::isnan(value)) std::printf(" | %s %.4g", name, value);
  }
  std::printf(" | ETA %s\n", format_duration(eta).c_str());
  std::fflush(stdout);
}

}  // namespace

TrainResult train(const TrainConfig& config, const TrainOptions& options) {
  validate(config);
  if (config.runner.torch_threads > 0) torch::set_num_threads(config.runner.torch_threads);
  torch::manual_seed(config.seed);  // network initialisation
  Loop loop(config, options);
  return loop.run();
}

}  // namespace dppo
