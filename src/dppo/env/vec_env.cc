#include "dppo/env/vec_env.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace dppo {

uint64_t mix_seed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

EnvPool::EnvPool(EnvSpec spec, const EnvFactory& make_env, int num_envs, int num_threads)
    : spec_(std::move(spec)), rngs_(num_envs), pool_(std::min(num_threads, num_envs)) {
  if (num_envs <= 0) throw std::invalid_argument("EnvPool: num_envs must be positive");
  for (int i = 0; i < num_envs; ++i) envs_.push_back(make_env());
  const size_t obs_size = static_cast<size_t>(num_envs) * spec_.num_obs;
  obs_.assign(obs_size, 0.f);
  final_obs_.assign(obs_size, 0.f);
  rewards_.assign(num_envs, 0.f);
  terminated_.assign(num_envs, 0);
  timed_out_.assign(num_envs, 0);
  running_return_.assign(num_envs, 0.0);
  running_length_.assign(num_envs, 0);
  finished_.resize(num_envs);
}

void EnvPool::reset(uint64_t seed) {
  for (int i = 0; i < num_envs(); ++i) {
    rngs_[i].seed(mix_seed(seed, i));
    envs_[i]->reset(rngs_[i]);
    envs_[i]->observe(&obs_[static_cast<size_t>(i) * spec_.num_obs]);
    running_return_[i] = 0;
    running_length_[i] = 0;
    finished_[i].clear();
  }
}

void EnvPool::fix_beta(int i, std::optional<double> beta) {
  if (!envs_.at(i)->fix_beta(beta)) throw std::invalid_argument("this task has no beta");
  envs_[i]->observe(&obs_[static_cast<size_t>(i) * spec_.num_obs]);
}

void EnvPool::step(std::span<const float> actions) {
  if (actions.size() != static_cast<size_t>(num_envs()) * spec_.num_actions) {
    throw std::invalid_argument("EnvPool::step: expected num_envs x num_actions actions");
  }
  pool_.parallel_for(num_envs(), [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      step_env(i, actions.data() + static_cast<size_t>(i) * spec_.num_actions);
    }
  });
}

void EnvPool::step_env(int i, const float* action) {
  Env& env = *envs_[i];
  const auto result = env.step(action, rngs_[i]);
  float* obs = &obs_[static_cast<size_t>(i) * spec_.num_obs];
  rewards_[i] = result.reward;
  terminated_[i] = result.terminated;
  timed_out_[i] = result.timed_out && !result.terminated;
  running_return_[i] += result.reward;
  running_length_[i] += 1;
  if (result.terminated || result.timed_out) {
    EpisodeRecord record{i,
                         running_return_[i],
                         running_length_[i],
                         result.terminated,
                         !result.terminated,
                         std::vector<double>(spec_.episode_metrics.size())};
    env.episode_metrics(record.metrics.data());
    finished_[i].push_back(std::move(record));
    env.observe(&final_obs_[static_cast<size_t>(i) * spec_.num_obs]);
    env.reset(rngs_[i]);
    running_return_[i] = 0;
    running_length_[i] = 0;
  }
  env.observe(obs);
}

std::vector<int64_t> EnvPool::curriculum_state() const {
  std::vector<int64_t> all;
  for (const auto& env : envs_) {
    const auto state = env->curriculum_state();
    all.insert(all.end(), state.begin(), state.end());
  }
  return all;
}

void EnvPool::restore_curriculum_state(std::span<const int64_t> state) {
  const size_t per_env = envs_.front()->curriculum_state().size();
  if (state.size() != per_env * envs_.size()) {
    throw std::invalid_argument("curriculum state of " + std::to_string(state.size()) +
                                " values does not fit " + std::to_string(envs_.size()) +
                                " envs of " + std::to_string(per_env) + " values");
  }
  for (size_t i = 0; i < envs_.size(); ++i) {
    envs_[i]->restore_curriculum_state(state.subspan(i * per_env, per_env));
  }
}

std::vector<EpisodeRecord> EnvPool::take_finished_episodes() {
  std::vector<EpisodeRecord> all;
  for (auto& list : finished_) {
    for (auto& record : list) all.push_back(std::move(record));
    list.clear();
  }
  return all;
}

}  // namespace dppo
