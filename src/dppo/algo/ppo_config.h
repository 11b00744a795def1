// The PPO / DPPO update's section ([ppo]); the critic's is in critic_config.h.
#pragma once

#include "dppo/algo/critic_config.h"
#include "dppo/util/enum_names.h"

namespace dppo {

enum class LearningRateSchedule { kAdaptive, kFixed };  // adaptive: on the policy's KL
inline constexpr EnumNames<LearningRateSchedule, 2> kScheduleNames{
    {{{LearningRateSchedule::kAdaptive, "adaptive"}, {LearningRateSchedule::kFixed, "fixed"}}}};

struct PpoConfig {
  int epochs = 5;
  int minibatches = 4;
  double clip = 0.2;
  double entropy_coef = 0.01;
  double value_coef = 1.0;
  bool clip_value_loss = true;  // expected critic only
  double max_grad_norm = 1.0;
  double learning_rate = 1e-3;
  LearningRateSchedule schedule = LearningRateSchedule::kAdaptive;
  double desired_kl = 0.01;
  double gamma = 0.99;
  double lambda = 0.95;  // GAE
  // What a terminal step bootstraps in a risk-distorted GAE. false (the paper): nothing, so that
  // ending an episode costs a policy its distorted value V_beta(s), which is lower the more
  // averse beta is: a fall is cheaper to the averse policy than to the seeking one. true: the
  // state's own risk premium V_beta(s) - E Z(s), so that ending costs every beta about the
  // expected value E Z(s) (distributional critic only; the value targets are unchanged).
  bool terminal_premium = false;
  bool normalize_advantages = true;
};

}  // namespace dppo
