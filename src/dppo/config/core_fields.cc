// The keys of the core sections (task, seed, env, risk, policy, critic, ppo, runner); each
// task declares its own keys in its folder.
#include "dppo/config/config_file.h"

namespace dppo {

std::vector<Field> core_fields(TrainConfig& c) {
  return {
      {"task", &c.task, "task to train (see `dppo train --help` for the list)"},
      {"seed", &c.seed, "seed of every random generator of the run", 0, 1e18},
      {"env.num_envs", &c.env.num_envs, "parallel environment instances", 1, 1 << 20},
      {"env.num_threads", &c.env.num_threads, "env stepping threads, 0 = all cores", 0, 256},
      choice_field("risk.metric", &c.risk.metric, kRiskMetricNames,
                   "risk metric applied to the value distribution in GAE"),
      {"risk.beta_range", &c.risk.beta_range,
       "[min, max] of the beta sampled per env; [] = the metric's default"},
      {"policy.actor_hidden", &c.policy.actor_hidden, "actor MLP hidden sizes", 1, 1 << 16},
      {"policy.critic_hidden", &c.policy.critic_hidden, "critic MLP hidden sizes", 1, 1 << 16},
      {"policy.activation",
       &c.policy.activation,
       "hidden activation",
       -kInf,
       kInf,
       {"elu", "relu", "tanh"}},
      {"policy.init_noise_std", &c.policy.init_noise_std, "initial action std", 1e-6, 100},
      {"policy.min_noise_std", &c.policy.min_noise_std, "lower clamp of the action std", 0, 100},
      {"policy.normalize_observations", &c.policy.normalize_observations,
       "empirical observation normalisation"},
      {"policy.critic_sees_beta", &c.policy.critic_sees_beta,
       "feed beta to the critic too (the paper does not)"},
      choice_field("critic.kind", &c.critic.kind, kCriticKindNames,
                   "expected = PPO, quantile = DPPO"),
      {"critic.num_quantiles", &c.critic.num_quantiles, "quantiles N of the critic", 1, 10000},
      choice_field("critic.loss", &c.critic.loss, kValueLossNames, "distributional critic loss"),
      {"critic.energy_samples", &c.critic.energy_samples,
       "energy loss: 0 = exact over all samples, > 0 = resample this many", 0, 100000},
      {"critic.huber_kappa", &c.critic.huber_kappa, "quantile Huber threshold", 1e-9, 1e9},
      {"critic.sr_lambda", &c.critic.sr_lambda, "SR(lambda): 0 = 1-step, 1 = N-step targets", 0, 1},
      {"ppo.epochs", &c.ppo.epochs, "passes over each rollout", 1, 1000},
      {"ppo.minibatches", &c.ppo.minibatches, "minibatches per epoch", 1, 100000},
      {"ppo.clip", &c.ppo.clip, "surrogate clip epsilon", 0, 10},
      {"ppo.entropy_coef", &c.ppo.entropy_coef, "entropy bonus coefficient", 0, 100},
      {"ppo.value_coef", &c.ppo.value_coef, "value loss coefficient", 0, 1e6},
      {"ppo.clip_value_loss", &c.ppo.clip_value_loss, "clipped value loss (expected critic)"},
      {"ppo.max_grad_norm", &c.ppo.max_grad_norm, "gradient norm clip", 0, 1e9},
      {"ppo.learning_rate", &c.ppo.learning_rate, "Adam learning rate (initial)", 1e-9, 1},
      choice_field("ppo.schedule", &c.ppo.schedule, kScheduleNames, "learning-rate schedule"),
      {"ppo.desired_kl", &c.ppo.desired_kl, "KL target of the adaptive schedule", 1e-9, 10},
      {"ppo.gamma", &c.ppo.gamma, "discount factor", 0, 1},
      {"ppo.lambda", &c.ppo.lambda, "GAE lambda", 0, 1},
      {"ppo.normalize_advantages", &c.ppo.normalize_advantages, "advantages to mean 0, std 1"},
      {"runner.iterations", &c.runner.iterations, "training iterations", 0, 1e9},
      {"runner.steps_per_env", &c.runner.steps_per_env, "rollout length per iteration", 1, 1e6},
      {"runner.save_interval", &c.runner.save_interval, "iterations between numbered checkpoints",
       1, 1e9},
      {"runner.torch_threads", &c.runner.torch_threads, "LibTorch threads, 0 = all cores", 0, 256},
      {"runner.tensorboard", &c.runner.tensorboard,
       "write TensorBoard event files (events.out.tfevents.*) beside metrics.jsonl"},
  };
}

}  // namespace dppo
