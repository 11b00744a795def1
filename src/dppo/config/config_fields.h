// The declaration of configurable keys (internal to config/): each key once, with its type,
// range or choices and its documentation.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "dppo/config/locomotion_config.h"

namespace dppo {

using FieldRef = std::variant<int*, double*, bool*, std::string*, uint64_t*, std::vector<int>*,
                              std::vector<double>*>;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Field {
  std::string key;
  FieldRef ref;
  std::string doc;
  double min = -kInf;  // numbers and list elements
  double max = kInf;
  std::vector<std::string> choices = {};  // strings
};

// The keys of the locomotion task, "locomotion.*".
std::vector<Field> locomotion_fields(LocomotionConfig& c);

}  // namespace dppo
