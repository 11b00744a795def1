#include "dppo/algo/algorithm.h"

#include <limits>

namespace dppo {

void require_finite_parameters(const torch::nn::Module& module, const std::string& prefix) {
  for (const auto& item : module.named_parameters()) {
    if (!torch::isfinite(item.value()).all().item().toBool()) {
      throw NumericalError("parameter " + prefix + item.key() + " is not finite after the update");
    }
  }
}

double stat(const UpdateStats& stats, const std::string& name) {
  for (const auto& [key, value] : stats) {
    if (key == name) return value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace dppo
