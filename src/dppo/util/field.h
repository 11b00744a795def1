// A configurable key: its name, where its value lives, its documentation and what it accepts.
// Each part of the system declares the keys of its own config section as a list of fields
// (tasks in their folders, the core sections in config/core_fields.cc); config/ parses and prints
// them all the same way.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "dppo/util/enum_names.h"

namespace dppo {

// An enum held in a config struct, read and written by name.
struct ChoiceRef {
  std::function<std::string()> get;
  std::function<void(const std::string&)> set;  // called with one of Field::choices only
};

using FieldRef = std::variant<int*, double*, bool*, std::string*, uint64_t*, std::vector<int>*,
                              std::vector<double>*, ChoiceRef>;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Field {
  std::string key;
  FieldRef ref;
  std::string doc;
  double min = -kInf;  // numbers and list elements
  double max = kInf;
  std::vector<std::string> choices = {};  // strings and enums
};

// A field for an enum whose names are `names`.
template <typename E, size_t N>
Field choice_field(std::string key, E* target, const EnumNames<E, N>& names, std::string doc) {
  ChoiceRef ref{[target, &names] { return std::string(names.name(*target)); },
                [target, &names](const std::string& text) { *target = names.parse(text); }};
  return {std::move(key), ref, std::move(doc), -kInf, kInf, names.names()};
}

// Bad config input: the message names the file or source, the key and what was expected.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace dppo
