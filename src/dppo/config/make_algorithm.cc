#include "dppo/config/make_algorithm.h"

#include "dppo/algo/algorithm_traits.h"
#include "dppo/algo/ppo.h"
#include "dppo/algo/sac.h"

namespace dppo {

PolicyShape policy_shape(const TrainConfig& config, const EnvSpec& spec) {
  const bool off_policy = algorithm_traits(config.algorithm).off_policy;
  return {spec.num_obs, spec.num_actions, spec.beta_column, config.critic.outputs(),
          off_policy ? config.sac.action_limit : 0.0};
}

double discount(const TrainConfig& config) {
  return algorithm_traits(config.algorithm).off_policy ? config.sac.gamma : config.ppo.gamma;
}

std::unique_ptr<Algorithm> make_algorithm(const TrainConfig& config, const EnvSpec& spec,
                                          int64_t num_envs,
                                          std::shared_ptr<Collective> collective) {
  ActorCritic policy(policy_shape(config, spec), config.policy);
  const uint64_t seed = rank_seed(config.seed, collective->rank());
  switch (config.algorithm) {
    case AlgorithmKind::kPpo:
      return std::make_unique<Ppo>(policy, config.ppo, config.critic, config.risk.metric, num_envs,
                                   config.runner.steps_per_env, seed, std::move(collective));
    case AlgorithmKind::kSac:
    case AlgorithmKind::kDsac:  // Sac learns a quantile critic when critic.kind says so
      return std::make_unique<Sac>(policy, config.sac, config.critic, config.risk.metric, seed,
                                   std::move(collective));
  }
  throw std::logic_error("make_algorithm: no factory for the config's algorithm");
}

}  // namespace dppo
