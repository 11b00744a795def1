// Names of an enum's values, for the config boundary: strings are parsed into enums once, when a
// config is read, and printed back when it is written.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dppo {

template <typename E, size_t N>
struct EnumNames {
  std::array<std::pair<E, std::string_view>, N> entries;

  std::string_view name(E value) const {
    for (const auto& [e, n] : entries) {
      if (e == value) return n;
    }
    return "?";
  }
  // Throws std::invalid_argument listing the accepted names.
  E parse(std::string_view text) const {
    for (const auto& [e, n] : entries) {
      if (n == text) return e;
    }
    std::string message(1, '\'');
    message.append(text).append("' is not one of:");
    for (const auto& n : names()) message.append(message.back() == ':' ? " " : ", ").append(n);
    throw std::invalid_argument(message);
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& entry : entries) out.emplace_back(entry.second);
    return out;
  }
};

}  // namespace dppo
