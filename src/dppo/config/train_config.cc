#include "dppo/config/train_config.h"

namespace dppo {

RiskMetric risk_metric(const TrainConfig& config) { return parse_risk_metric(config.risk.metric); }

BetaRange beta_range(const TrainConfig& config) {
  const auto& range = config.risk.beta_range;
  if (range.size() == 2) return {range[0], range[1]};
  return default_training_range(risk_metric(config));
}

bool is_distributional(const TrainConfig& config) { return config.critic.kind == "quantile"; }

}  // namespace dppo
