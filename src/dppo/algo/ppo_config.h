// The sections of PPO / DPPO: the critic (expected value or quantiles, its loss and targets) and
// the PPO update itself.
#pragma once

#include "dppo/util/enum_names.h"

namespace dppo {

enum class CriticKind { kExpected, kQuantile };  // PPO | DPPO
inline constexpr EnumNames<CriticKind, 2> kCriticKindNames{
    {{{CriticKind::kExpected, "expected"}, {CriticKind::kQuantile, "quantile"}}}};

enum class ValueLoss { kEnergy, kQuantileHuber, kQuantileL1 };
inline constexpr EnumNames<ValueLoss, 3> kValueLossNames{
    {{{ValueLoss::kEnergy, "energy"},
      {ValueLoss::kQuantileHuber, "quantile_huber"},
      {ValueLoss::kQuantileL1, "quantile_l1"}}}};

enum class LearningRateSchedule { kAdaptive, kFixed };  // adaptive: on the policy's KL
inline constexpr EnumNames<LearningRateSchedule, 2> kScheduleNames{
    {{{LearningRateSchedule::kAdaptive, "adaptive"}, {LearningRateSchedule::kFixed, "fixed"}}}};

struct CriticConfig {
  CriticKind kind = CriticKind::kQuantile;
  int num_quantiles = 50;
  ValueLoss loss = ValueLoss::kEnergy;  // quantile kind only
  int energy_samples = 0;  // 0 = exact over all quantiles; > 0 = resample this many (authors: 100)
  double huber_kappa = 1.0;
  double sr_lambda = 1.0;  // SR(lambda) target mixing: 0 = 1-step, 1 = N-step
  // calibration on training's own episodes (value_calibration.h), quantile kind only: each env's
  // state every this many steps is resolved against its realised return (0 = off), the figures
  // over the last calibration_window iterations
  int calibration_every = 50;
  int calibration_window = 10;

  bool distributional() const { return kind == CriticKind::kQuantile; }
  int outputs() const { return distributional() ? num_quantiles : 1; }
};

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
