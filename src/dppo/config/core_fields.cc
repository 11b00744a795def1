// The keys of the core sections (task, seed, algorithm, env, risk, policy, critic, ppo, sac,
// runner); each
// task declares its own keys in its folder.
#include <sstream>

#include "dppo/config/config_file.h"
#include "dppo/risk/distortion.h"

namespace dppo {

namespace {

// the metric's sign convention and ranges (risk/distortion.cc's table), where beta_range is set
std::string beta_help(RiskMetric metric) {
  const auto& info = risk_metric_info(metric);
  std::ostringstream help;
  help << info.sign_convention << "; valid [" << info.valid.min << ", " << info.valid.max
       << "], default [" << info.training.min << ", " << info.training.max << "]";
  return help.str();
}

}  // namespace

std::vector<Field> core_fields(TrainConfig& c) {
  return {
      {"task", &c.task, "task to train (see `dppo train --help` for the list)"},
      {"seed", &c.seed, "seed of every random generator of the run", 0, 1e18},
      choice_field("algorithm", &c.algorithm, kAlgorithmNames,
                   "ppo (PPO / DPPO by critic.kind) | sac | dsac (off-policy, section [sac])"),
      {"env.num_envs", &c.env.num_envs, "parallel environment instances", 1, 1 << 20},
      {"env.num_threads", &c.env.num_threads,
       "env stepping threads, 0 = all cores (shared by --nproc ranks)", 0, 256},
      choice_field("risk.metric", &c.risk.metric, kRiskMetricNames,
                   "risk metric applied to the value distribution in GAE"),
      {"risk.beta_range", &c.risk.beta_range,
       "[min, max] of the beta sampled per env; [] = the metric's default; " +
           beta_help(c.risk.metric)},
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
      {"critic.calibration_every", &c.critic.calibration_every,
       "steps of an env between two states whose predicted quantiles are resolved against their "
       "realised return (in-training calibration, critic/* metrics); 0 = off",
       0, 1000000},
      {"critic.calibration_window", &c.critic.calibration_window,
       "iterations of resolved states the critic/* metrics are over", 1, 100000},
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
      {"ppo.terminal_premium", &c.ppo.terminal_premium,
       "a terminal step bootstraps its state's risk premium V_beta - E Z, not 0 (false: the "
       "paper; a fall then costs the averse policy less than the seeking one)"},
      {"ppo.normalize_advantages", &c.ppo.normalize_advantages, "advantages to mean 0, std 1"},
      {"sac.actor_learning_rate", &c.sac.actor_learning_rate, "actor Adam learning rate", 1e-9, 1},
      {"sac.critic_learning_rate", &c.sac.critic_learning_rate, "critics' Adam learning rate", 1e-9,
       1},
      {"sac.initial_alpha", &c.sac.initial_alpha, "initial entropy temperature", 1e-9, 1e6},
      {"sac.alpha_learning_rate", &c.sac.alpha_learning_rate,
       "temperature Adam learning rate (0 = fixed temperature)", 0, 1},
      {"sac.target_entropy_per_action", &c.sac.target_entropy_per_action,
       "target entropy / number of actions (Haarnoja et al.: -1)", -100, 100},
      {"sac.polyak", &c.sac.polyak, "target networks: polyak * target + (1 - polyak) * online", 0,
       1},
      {"sac.max_grad_norm", &c.sac.max_grad_norm, "gradient norm clip", 0, 1e9},
      {"sac.gamma", &c.sac.gamma, "discount factor", 0, 1},
      {"sac.action_limit", &c.sac.action_limit, "actions are action_limit * tanh(u)", 1e-6, 1e6},
      {"sac.replay_size", &c.sac.replay_size, "replay buffer capacity (transitions)", 1, 1e9},
      {"sac.batch_size", &c.sac.batch_size, "transitions per gradient step", 1, 1e7},
      {"sac.gradient_steps", &c.sac.gradient_steps, "gradient steps per iteration", 1, 1e6},
      {"sac.learning_starts", &c.sac.learning_starts,
       "transitions of uniform random actions before the first update", 0, 1e9},
      {"runner.iterations", &c.runner.iterations, "training iterations", 1, 1e9},
      {"runner.steps_per_env", &c.runner.steps_per_env, "rollout length per iteration", 1, 1e6},
      {"runner.save_interval", &c.runner.save_interval, "iterations between numbered checkpoints",
       1, 1e9},
      {"runner.torch_threads", &c.runner.torch_threads,
       "LibTorch threads, 0 = all cores (shared by --nproc ranks)", 0, 256},
      {"runner.tensorboard", &c.runner.tensorboard,
       "write TensorBoard event files (events.out.tfevents.*) beside metrics.jsonl"},
  };
}

}  // namespace dppo
