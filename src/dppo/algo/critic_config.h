// The critic's section ([critic]), read by every algorithm: an expected value (PPO, SAC) or
// quantiles (DPPO, DSAC), its loss, its targets and its calibration on training's own episodes.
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

}  // namespace dppo
