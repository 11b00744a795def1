#include "dppo/runner/trainer.h"

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <fstream>

#include "dppo/algo/ppo.h"
#include "dppo/config/config_file.h"
#include "dppo/runner/checkpoint.h"
#include "dppo/runner/env_tensors.h"
#include "dppo/runner/metrics_log.h"
#include "dppo/tasks/registry.h"

namespace dppo {

namespace {

using Clock = std::chrono::steady_clock;

class Loop {
 public:
  Loop(const TrainConfig& config, const TrainOptions& options)
      : config_(config),
        options_(options),
        env_(make_task(config, {}, config.env.num_envs)),
        policy_(policy_shape(config, env_->spec().num_obs, env_->spec().num_actions,
                             env_->spec().beta_column),
                config.policy),
        ppo_(policy_, config),
        generator_(at::make_generator<at::CPUGeneratorImpl>(config.seed)),
        log_(options.run_dir / "metrics.jsonl", options.resume) {}

  TrainResult run();

 private:
  bool stopping() const { return options_.stop_requested && options_.stop_requested->load(); }
  bool collect(Rollout& rollout, std::vector<EpisodeRecord>& episodes);
  void record_timeouts(Rollout& rollout, int64_t t);
  void save(const std::filesystem::path& path);
  void report(const Rollout& rollout, const std::vector<EpisodeRecord>& episodes,
              const UpdateStats& stats, double iteration_seconds, double update_seconds);

  TrainConfig config_;
  TrainOptions options_;
  std::unique_ptr<VecEnv> env_;
  ActorCritic policy_;
  Ppo ppo_;
  torch::Generator generator_;
  MetricsLog log_;
  TrainingState state_;
  double last_mean_return_ = 0;
};

bool Loop::collect(Rollout& r, std::vector<EpisodeRecord>& episodes) {
  torch::NoGradGuard no_grad;
  const EnvSpec& spec = env_->spec();
  const int64_t n = env_->num_envs();
  r.action_std = policy_->actor->std().detach().clone();
  for (int64_t t = 0; t < r.steps(); ++t) {
    if (stopping()) return false;
    const auto raw = view_rows(env_->obs(), n, spec.num_obs);  // read before the step only
    policy_->update_normalizer(raw);
    const auto obs = policy_->normalize(raw);
    const auto mean = policy_->action_mean(obs);
    const auto actions = mean + r.action_std * torch::randn(mean.sizes(), generator_);
    r.obs[t] = obs;
    r.actions[t] = actions;
    r.means[t] = mean;
    r.log_probs[t] = policy_->actor->log_prob(mean, actions);
    r.values[t] = policy_->critic_values(obs);
    if (spec.beta_column >= 0) r.beta[t] = raw.select(1, spec.beta_column);

    const auto contiguous = actions.contiguous();
    env_->step({contiguous.data_ptr<float>(), static_cast<size_t>(contiguous.numel())});
    r.rewards[t] = view_column(env_->rewards());
    r.terminated[t] = flags(env_->terminated());
    r.timed_out[t] = flags(env_->timed_out());
    record_timeouts(r, t);
    for (auto& e : env_->take_finished_episodes()) episodes.push_back(std::move(e));
  }
  r.last_values =
      policy_->critic_values(policy_->normalize(view_rows(env_->obs(), n, spec.num_obs)));
  return true;
}

// critic outputs at the true final observation of timed-out episodes, for bootstrapping
void Loop::record_timeouts(Rollout& r, int64_t t) {
  const auto index = r.timed_out[t].nonzero().squeeze(1);
  if (index.numel() == 0) return;
  const auto final_obs = view_rows(env_->final_obs(), env_->num_envs(), env_->spec().num_obs);
  const auto values = policy_->critic_values(policy_->normalize(final_obs.index_select(0, index)));
  r.at_timeout[t].index_copy_(0, index, values);
}

void Loop::save(const std::filesystem::path& path) {
  state_.learning_rate = ppo_.learning_rate();
  state_.env_state = env_->curriculum_state();
  save_checkpoint(path, config_, policy_, ppo_.optimizer(), generator_, state_);
}

TrainResult Loop::run() {
  std::filesystem::create_directories(options_.run_dir);
  const auto latest = options_.run_dir / "latest.pt";
  if (options_.resume) {
    state_ = restore_checkpoint(latest, policy_, ppo_.optimizer(), generator_);
    ppo_.set_learning_rate(state_.learning_rate);
  }
  std::ofstream(options_.run_dir / "config.toml") << to_toml(config_);
  // a resumed run starts fresh episodes, seeded by where it resumes
  if (options_.resume && !state_.env_state.empty()) {
    env_->restore_curriculum_state(state_.env_state);
  }
  env_->reset(mix_seed(config_.seed, state_.iteration));
  env_->set_trained_steps(state_.total_steps / env_->num_envs());
  Rollout rollout(config_.runner.steps_per_env, env_->num_envs(), policy_->shape());
  TrainResult result;
  while (state_.iteration < config_.runner.iterations) {
    const auto start = Clock::now();
    std::vector<EpisodeRecord> episodes;
    if (!collect(rollout, episodes)) {
      result.interrupted = true;
      break;
    }
    const auto update_start = Clock::now();
    ppo_.compute_targets(rollout, generator_);
    const UpdateStats stats = ppo_.update(rollout, generator_);
    const auto end = Clock::now();
    ++state_.iteration;
    state_.total_steps += rollout.steps() * rollout.envs();
    const double seconds = std::chrono::duration<double>(end - start).count();
    state_.elapsed_seconds += seconds;
    save(latest);
    const bool last = state_.iteration == config_.runner.iterations;
    if (state_.iteration % config_.runner.save_interval == 0 || last) {
      save(options_.run_dir / ("checkpoint_" + std::to_string(state_.iteration) + ".pt"));
    }
    report(rollout, episodes, stats, seconds,
           std::chrono::duration<double>(end - update_start).count());
    if (stopping()) {
      result.interrupted = true;
      break;
    }
  }
  result.iterations = state_.iteration;
  result.mean_return = last_mean_return_;
  return result;
}

void Loop::report(const Rollout& rollout, const std::vector<EpisodeRecord>& episodes,
                  const UpdateStats& stats, double iteration_seconds, double update_seconds) {
  const EpisodeSummary summary = summarize(episodes, env_->spec().episode_metrics.size());
  if (summary.episodes > 0) last_mean_return_ = summary.mean_return;
  const double steps_per_second = rollout.steps() * rollout.envs() / iteration_seconds;
  MetricsRow row;
  row.add("iteration", state_.iteration)
      .add("total_steps", state_.total_steps)
      .add("elapsed_s", state_.elapsed_seconds)
      .add("steps_per_s", steps_per_second)
      .add("update_s", update_seconds)
      .add("episodes", summary.episodes)
      .add("mean_return", summary.mean_return)
      .add("mean_length", summary.mean_length)
      .add("termination_rate", summary.termination_rate)
      .add("surrogate_loss", stats.surrogate_loss)
      .add("value_loss", stats.value_loss)
      .add("entropy", stats.entropy)
      .add("kl", stats.kl)
      .add("clip_fraction", stats.clip_fraction)
      .add("learning_rate", stats.learning_rate)
      .add("action_std", policy_->actor->std().mean().item<double>());
  const auto& names = env_->spec().episode_metrics;
  for (size_t m = 0; m < names.size(); ++m) row.add("episode/" + names[m], summary.metrics[m]);
  log_.write(row);
  if (!options_.print_progress) return;
  const double eta = (config_.runner.iterations - state_.iteration) * iteration_seconds;
  std::printf(
      "it %5lld/%d | %7.0f steps/s | return %8.3f | len %6.1f | value loss %8.4f | surrogate "
      "%7.4f | entropy %6.3f | lr %.1e | ETA %s\n",
      static_cast<long long>(state_.iteration), config_.runner.iterations, steps_per_second,
      summary.mean_return, summary.mean_length, stats.value_loss, stats.surrogate_loss,
      stats.entropy, stats.learning_rate, format_duration(eta).c_str());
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
