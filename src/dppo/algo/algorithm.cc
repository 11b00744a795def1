#include "dppo/algo/algorithm.h"

#include <limits>

namespace dppo {

double stat(const UpdateStats& stats, const std::string& name) {
  for (const auto& [key, value] : stats) {
    if (key == name) return value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace dppo
