// A finite number written as text, all of it ("1.5", "-2e-3"; not "1.5x", "nan" or "").
#pragma once

#include <cmath>
#include <exception>
#include <optional>
#include <string>

namespace dppo {

inline std::optional<double> parse_finite_number(const std::string& text) {
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

}  // namespace dppo
