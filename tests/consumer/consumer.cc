// Uses dppo's public headers and library: a risk value from the pure math and one config key.
#include <cstdio>

#include "dppo/config/config_file.h"
#include "dppo/risk/distortion.h"

int main() {
  dppo::TrainConfig config;
  dppo::apply_override(config, "risk.metric=cvar");
  // CVaR at beta 0.5 of the quantiles {1, 2, 3, 4} is the mean of the lower half, 1.5
  const double value = dppo::distorted_value(config.risk.metric, 0.5, {4, 3, 2, 1});
  std::printf("%s %.3f\n", dppo::to_string(config.risk.metric).c_str(), value);
  return value == 1.5 ? 0 : 1;
}
