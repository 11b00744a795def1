// The batched environment interface the runner trains on, and EnvPool, which batches independent
// single-environment instances over a thread pool with automatic reset.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "dppo/env/thread_pool.h"

namespace dppo {

using Rng = std::mt19937_64;

// An episode metric that evaluations show as a column of their tables.
struct ReportColumn {
  std::string metric;  // one of EnvSpec::episode_metrics
  std::string column;  // its name in tables and JSON rows
};

// Static description of a task's spaces and of what its evaluations report.
struct EnvSpec {
  int num_obs = 0;
  int num_actions = 0;
  int beta_column = -1;  // observation column holding the risk parameter beta (-1: none)
  std::vector<std::string> episode_metrics;  // names of per-episode task metrics
  std::string fall_metric;  // the episode metric that counts falls; "" = early terminations
  // the episode metric evaluations report as the return ("" = the sum of the training reward)
  std::string return_metric;
  std::vector<ReportColumn> report_columns;
  // the task clips actions to [-action_bound, action_bound]; observations lie within +-obs_bound
  double action_bound = std::numeric_limits<double>::infinity();
  double obs_bound = std::numeric_limits<double>::infinity();
  int max_episode_steps = 0;  // policy steps before a timeout (rsl_rl's max_episode_length)
};

// One finished episode.
struct EpisodeRecord {
  int env = 0;
  double episode_return = 0;    // undiscounted
  int length = 0;               // steps
  bool terminated = false;      // ended in a terminal state
  bool timed_out = false;       // ended by the time limit
  std::vector<double> metrics;  // EnvSpec::episode_metrics, in order
};

class VecEnv {
 public:
  virtual ~VecEnv() = default;
  virtual const EnvSpec& spec() const = 0;
  virtual int num_envs() const = 0;

  // Resets every env; env i draws from its own generator seeded by (seed, i).
  virtual void reset(uint64_t seed) = 0;
  // Advances every env by one step. actions: [num_envs, num_actions]. Envs whose episode ended are
  // reset at once: obs() is then the first observation of the next episode, final_obs() the last
  // observation of the one that ended.
  virtual void step(std::span<const float> actions) = 0;

  virtual std::span<const float> obs() const = 0;           // [num_envs, num_obs]
  virtual std::span<const float> final_obs() const = 0;     // [num_envs, num_obs], where done
  virtual std::span<const float> rewards() const = 0;       // [num_envs]
  virtual std::span<const uint8_t> terminated() const = 0;  // [num_envs]
  virtual std::span<const uint8_t> timed_out() const = 0;   // [num_envs]
  // Episodes finished since the last call, in env order.
  virtual std::vector<EpisodeRecord> take_finished_episodes() = 0;
  // Tells the envs how many steps each has already trained for (a resumed run), so that
  // schedules driven by training time continue instead of restarting.
  virtual void set_trained_steps(int64_t steps_per_env) {}
  // What a resumed run must get back besides the policy (e.g. terrain levels); restore it
  // before reset(). Throws std::invalid_argument when the state does not fit the batch.
  virtual std::vector<int64_t> curriculum_state() const { return {}; }
  virtual void restore_curriculum_state(std::span<const int64_t> state) {}
};

// One environment instance, stepped by EnvPool.
class Env {
 public:
  struct StepResult {
    float reward = 0;
    bool terminated = false;
    bool timed_out = false;
  };
  virtual ~Env() = default;
  virtual void reset(Rng& rng) = 0;
  virtual StepResult step(const float* action, Rng& rng) = 0;
  virtual void observe(float* obs) const = 0;
  // Values of EnvSpec::episode_metrics for the episode that just ended.
  virtual void episode_metrics(double* out) const {}
  virtual void set_trained_steps(int64_t steps) {}
  // Holds beta at `beta` from now on (nullopt: drawn again with each command, as in training);
  // false where the task has no beta.
  virtual bool fix_beta(std::optional<double> beta) { return false; }
  // A fixed number of values per env (0 = none).
  virtual std::vector<int64_t> curriculum_state() const { return {}; }
  virtual void restore_curriculum_state(std::span<const int64_t> state) {}
};

using EnvFactory = std::function<std::unique_ptr<Env>()>;

class EnvPool final : public VecEnv {
 public:
  EnvPool(EnvSpec spec, const EnvFactory& make_env, int num_envs, int num_threads);

  const EnvSpec& spec() const override { return spec_; }
  int num_envs() const override { return static_cast<int>(envs_.size()); }
  void reset(uint64_t seed) override;
  void step(std::span<const float> actions) override;
  std::span<const float> obs() const override { return obs_; }
  std::span<const float> final_obs() const override { return final_obs_; }
  std::span<const float> rewards() const override { return rewards_; }
  std::span<const uint8_t> terminated() const override { return terminated_; }
  std::span<const uint8_t> timed_out() const override { return timed_out_; }
  std::vector<EpisodeRecord> take_finished_episodes() override;
  void set_trained_steps(int64_t steps_per_env) override {
    for (auto& env : envs_) env->set_trained_steps(steps_per_env);
  }
  std::vector<int64_t> curriculum_state() const override;
  void restore_curriculum_state(std::span<const int64_t> state) override;
  // Env i's beta from its next step on (Env::fix_beta); throws std::invalid_argument where the
  // task has no beta.
  void fix_beta(int i, std::optional<double> beta);
  // The instance behind env i (viewers, profiling).
  const Env& env(int i) const { return *envs_[i]; }

 private:
  void step_env(int i, const float* action);

  EnvSpec spec_;
  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<Rng> rngs_;
  ThreadPool pool_;
  std::vector<float> obs_, final_obs_, rewards_;
  std::vector<uint8_t> terminated_, timed_out_;
  std::vector<double> running_return_;
  std::vector<int> running_length_;
  std::vector<std::vector<EpisodeRecord>> finished_;  // per env
};

// A 64-bit mix of (seed, stream) for independent generator seeds (splitmix64).
uint64_t mix_seed(uint64_t seed, uint64_t stream);

}  // namespace dppo
