#include "dppo/algo/make_algorithm.h"

#include "dppo/algo/ppo.h"
#include "dppo/algo/sac.h"

namespace dppo {

PolicyShape policy_shape(const TrainConfig& config, const EnvSpec& spec) {
  const bool off_policy = config.algorithm != AlgorithmKind::kPpo;
  return {spec.num_obs, spec.num_actions, spec.beta_column, config.critic.outputs(),
          off_policy ? config.sac.action_limit : 0.0};
}

std::unique_ptr<Algorithm> make_algorithm(const TrainConfig& config, const EnvSpec& spec,
                                          int64_t num_envs) {
  ActorCritic policy(policy_shape(config, spec), config.policy);
  if (config.algorithm == AlgorithmKind::kPpo) {
    return std::make_unique<Ppo>(policy, config.ppo, config.critic, config.risk.metric, num_envs,
                                 config.runner.steps_per_env, config.seed);
  }
  return std::make_unique<Sac>(policy, config.sac, config.critic, config.risk.metric, config.seed);
}

}  // namespace dppo
