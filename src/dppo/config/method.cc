#include "dppo/config/method.h"

#include "dppo/algo/algorithm_traits.h"
#include "dppo/config/task_registry.h"
#include "dppo/risk/distortion.h"

namespace dppo {

std::string algorithm_name(const TrainConfig& config) {
  if (const auto shaping = reward_shaping(config)) return shaping->name;
  const auto& traits = algorithm_traits(config.algorithm);
  if (!config.critic.distributional()) return traits.expected_name;
  return std::string(traits.distributional_name) + "-" + to_string(config.risk.metric);
}

std::vector<double> default_sweep_betas(const TrainConfig& config) {
  if (const auto shaping = reward_shaping(config)) return shaping->sweep_betas;
  return risk_metric_info(config.risk.metric).sweep_betas;
}

}  // namespace dppo
