#include "dppo/runner/trainer.h"

#include <torch/torch.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <span>
#include <vector>

#include "dppo/checkpoint/checkpoint.h"
#include "dppo/checkpoint/env_tensors.h"
#include "dppo/config/config_file.h"
#include "dppo/config/make_algorithm.h"
#include "dppo/config/task_registry.h"
#include "dppo/distributed/data_parallel.h"
#include "dppo/env/episode_summary.h"
#include "dppo/runner/metrics_log.h"
#include "dppo/runner/run_lock.h"
#include "dppo/runner/tensorboard_writer.h"
#include "dppo/util/cpu_time.h"
#include "dppo/util/files.h"
#include "dppo/util/threads.h"

namespace dppo {

namespace {

// The episodes that ended on every rank in one summary.
EpisodeSummary over_ranks(Collective& collective, EpisodeSummary s) {
  if (collective.alone()) return s;
  const double n = static_cast<double>(s.episodes);
  std::vector<double> sums{n, s.mean_return * n, s.mean_length * n, s.termination_rate * n};
  for (double m : s.metrics) sums.push_back(m * n);
  auto t = torch::tensor(sums, torch::kFloat64);
  collective.sum({t});
  const double total = t[0].item<double>();
  const auto mean = [&](int64_t i) { return total > 0 ? t[i].item<double>() / total : 0.0; };
  s.episodes = static_cast<int64_t>(total);
  s.mean_return = mean(1);
  s.mean_length = mean(2);
  s.termination_rate = mean(3);
  for (size_t m = 0; m < s.metrics.size(); ++m) s.metrics[m] = mean(4 + m);
  return s;
}

// An update's statistics averaged over the ranks (each rank's losses are over its own samples).
UpdateStats over_ranks(Collective& collective, UpdateStats stats) {
  if (collective.alone() || stats.empty()) return stats;
  std::vector<double> values;
  for (const auto& entry : stats) values.push_back(entry.second);
  auto t = torch::tensor(values, torch::kFloat64);
  collective.sum({t});
  for (size_t i = 0; i < stats.size(); ++i) {
    stats[i].second = t[i].item<double>() / collective.size();
  }
  return stats;
}

class Loop {
 public:
  Loop(const TrainConfig& config, const TrainOptions& options)
      : config_(config),
        options_(options),
        collective_(options.collective ? options.collective : std::make_shared<Collective>()),
        leader_(collective_->rank() == 0),
        env_(make_task(config, {}, config.env.num_envs)),
        algorithm_(make_algorithm(config, env_->spec(), env_->num_envs(), collective_)) {}

  TrainResult run();

 private:
  // a stop asked of any rank stops every rank at the same step
  bool stopping() const {
    return collective_->any(options_.stop_requested && options_.stop_requested->load());
  }
  void open_run_directory();
  void restore();
  std::vector<int64_t> curriculum_of_every_rank() const;
  void restore_curriculum(const std::vector<int64_t>& saved);
  // every rank's samples per iteration
  int64_t samples_per_iteration() const {
    return int64_t{config_.runner.steps_per_env} * env_->num_envs() * collective_->size();
  }
  void check_ranks_agree(const std::string& when) {
    if (collective_->alone()) return;  // the hash is only worth its cost with ranks to compare
    require_identical(*collective_, fingerprint(*algorithm_->policy()), "the parameters " + when);
  }
  bool collect(std::vector<EpisodeRecord>& episodes);
  torch::Tensor observations() const {
    return view_rows(env_->obs(), env_->num_envs(), env_->spec().num_obs);
  }
  UpdateStats update();
  void save(const std::filesystem::path& path);
  void report(const std::vector<EpisodeRecord>& episodes, const UpdateStats& stats,
              const PhaseTime& collection, const PhaseTime& update);

  TrainConfig config_;
  TrainOptions options_;
  std::shared_ptr<Collective> collective_;
  bool leader_;  // rank 0: the one that writes
  std::unique_ptr<VecEnv> env_;
  std::unique_ptr<Algorithm> algorithm_;
  std::optional<MetricsLog> log_;  // opened once the resumed iteration is known
  std::optional<TensorBoardWriter> tensorboard_;
  TrainingState state_;
  double last_mean_return_ = 0;
  RecentEpisodes recent_;  // the last 100 episodes of this rank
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
  save_checkpoint(path, config_, *algorithm_, state_);
}

// Every rank's curriculum, rank after rank (a run alone: its own, as before ranks existed).
std::vector<int64_t> Loop::curriculum_of_every_rank() const {
  const auto mine = env_->curriculum_state();
  if (collective_->alone() || mine.empty()) return mine;
  const auto n = static_cast<int64_t>(mine.size());
  auto all = torch::zeros({collective_->size(), n}, torch::kLong);
  all[collective_->rank()].copy_(torch::tensor(at::ArrayRef<int64_t>(mine)));
  collective_->sum({all});
  const auto* values = all.data_ptr<int64_t>();
  return {values, values + all.numel()};
}

// This rank's part of a saved curriculum: its own where the saving run had this rank (with as
// many envs), else rank 0's.
void Loop::restore_curriculum(const std::vector<int64_t>& saved) {
  const size_t n = env_->curriculum_state().size();
  if (saved.empty() || n == 0 || saved.size() % n != 0) {
    if (!saved.empty()) env_->restore_curriculum_state(saved);  // the env names what is wrong
    return;
  }
  const size_t rank = static_cast<size_t>(collective_->rank());
  const size_t from = rank < saved.size() / n ? rank * n : 0;
  env_->restore_curriculum_state(std::span<const int64_t>(saved).subspan(from, n));
}

// Rank 0's run directory: locked, cleared of interrupted writes, its logs cut back to the
// checkpoint resumed from.
void Loop::open_run_directory() {
  // temporary files of writes a kill interrupted (the run directory is locked: none is live)
  for (const auto& entry : std::filesystem::directory_iterator(options_.run_dir)) {
    if (entry.path().extension() == ".tmp") std::filesystem::remove(entry.path());
  }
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
}

// Rank 0 reads latest.pt (or the checkpoint a new run starts from) and every rank restores from
// its bytes; ranks > 0 then draw their own random streams.
void Loop::restore() {
  const bool resume = options_.resume;
  const auto from = resume ? options_.run_dir / "latest.pt" : options_.start_from;
  const std::string bytes = collective_->broadcast(leader_ ? read_regular_file(from) : "");
  state_ = resume ? restore_checkpoint(bytes, from, *algorithm_)
                  : start_from_checkpoint(bytes, from, *algorithm_);
  if (!leader_) {
    algorithm_->reseed(rank_seed(mix_seed(config_.seed, state_.iteration), collective_->rank()));
  }
}

TrainResult Loop::run() {
  std::optional<RunDirLock> lock;
  if (leader_) lock.emplace(options_.run_dir);
  const auto latest = options_.run_dir / "latest.pt";
  const bool restored = options_.resume || !options_.start_from.empty();
  if (restored) restore();
  if (leader_) open_run_directory();
  check_ranks_agree("at the start");
  // a resumed run starts fresh episodes, seeded by where it resumes (every rank its own), on the
  // curriculum each rank had
  if (restored) restore_curriculum(state_.env_state);
  env_->reset(rank_seed(mix_seed(config_.seed, state_.iteration), collective_->rank()));
  env_->set_trained_steps(state_.total_steps / (env_->num_envs() * collective_->size()));
  const auto summary = algorithm_->summary();
  if (leader_ && options_.print_progress && !summary.empty()) std::printf("%s\n", summary.c_str());
  TrainResult result;
  while (state_.iteration < config_.runner.iterations) {
    const PhaseClock start;
    std::vector<EpisodeRecord> episodes;
    if (!collect(episodes)) {
      result.interrupted = true;
      break;
    }
    const PhaseClock update_start;
    const UpdateStats stats = update();
    const PhaseClock end;
    ++state_.iteration;
    check_ranks_agree("after iteration " + std::to_string(state_.iteration));
    state_.total_steps += samples_per_iteration();
    const PhaseTime collection = between(start, update_start),
                    learning = between(update_start, end);
    state_.elapsed_seconds += collection.seconds + learning.seconds;
    report(episodes, stats, collection, learning);
    // the numbered checkpoint before latest.pt: a kill between them repeats the iteration
    state_.env_state = curriculum_of_every_rank();
    const bool last = state_.iteration == config_.runner.iterations;
    if (leader_ && (state_.iteration % config_.runner.save_interval == 0 || last)) {
      save(options_.run_dir / ("checkpoint_" + std::to_string(state_.iteration) + ".pt"));
    }
    if (leader_) save(latest);
    if (stopping()) {
      result.interrupted = true;
      break;
    }
  }
  result.iterations = state_.iteration;
  result.mean_return = last_mean_return_;
  result.fingerprint = fingerprint(*algorithm_->policy());
  collective_->barrier();  // no rank leaves while another still needs it
  return result;
}

void Loop::report(const std::vector<EpisodeRecord>& episodes, const UpdateStats& stats,
                  const PhaseTime& collection, const PhaseTime& update) {
  const EpisodeSummary summary =
      over_ranks(*collective_, summarize(episodes, env_->spec().episode_metrics.size()));
  const UpdateStats mean_stats = over_ranks(*collective_, stats);
  if (summary.episodes > 0) last_mean_return_ = summary.mean_return;
  recent_.add(episodes);
  // every rank's last 100 episodes
  auto recent =
      torch::tensor({recent_.count(), recent_.return_sum(), recent_.length_sum()}, torch::kFloat64);
  if (!collective_->alone()) collective_->sum({recent});
  const double recent_count = recent[0].item<double>();
  const auto recent_mean = [&](int i) {
    return recent_count > 0 ? recent[i].item<double>() / recent_count : std::nan("");
  };
  if (!leader_) return;
  // an iteration in which no episode ended has no episode statistics (null in metrics.jsonl)
  const auto seen = [&](double value) { return summary.episodes > 0 ? value : std::nan(""); };
  const double iteration_seconds = collection.seconds + update.seconds;
  const double steps_per_second = samples_per_iteration() / iteration_seconds;
  MetricsRow row;
  row.add("iteration", state_.iteration)
      .add("total_steps", state_.total_steps)
      .add("elapsed_s", state_.elapsed_seconds)
      .add("steps_per_s", steps_per_second)
      .add("update_s", update.seconds)
      // the cores each phase kept busy (this rank's process): what overlapping them could gain
      .add("collect_cores", collection.cores)
      .add("update_cores", update.cores)
      .add("episodes", summary.episodes)
      .add("mean_return", seen(summary.mean_return))
      .add("mean_length", seen(summary.mean_length))
      .add("termination_rate", seen(summary.termination_rate))
      .add("recent_return", recent_mean(1))
      .add("recent_length", recent_mean(2));
  for (const auto& [name, value] : mean_stats) row.add(name, value);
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
    const double value = stat(mean_stats, name);
    if (!std::isnan(value)) std::printf(" | %s %.4g", name, value);
  }
  std::printf(" | ETA %s\n", format_duration(eta).c_str());
  std::fflush(stdout);
}

}  // namespace

TrainResult train(const TrainConfig& config, const TrainOptions& options) {
  validate(config);
  torch::set_num_threads(resolve_threads(config.runner.torch_threads));
  torch::manual_seed(config.seed);  // network initialisation
  Loop loop(config, options);
  return loop.run();
}

}  // namespace dppo
