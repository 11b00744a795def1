// "a, b, c": a list of names as error messages and help texts print it.
#pragma once

#include <string>
#include <vector>

namespace dppo {

inline std::string join(const std::vector<std::string>& items,
                        const std::string& separator = ", ") {
  std::string text;
  for (const auto& item : items) text += (text.empty() ? "" : separator) + item;
  return text;
}

}  // namespace dppo
