#include "dppo/config/toml_guard.h"

#include <algorithm>

#include "dppo/config/field.h"

namespace dppo {

void check_toml_text(std::string_view text, const std::string& source) {
  const auto bad = std::find_if(text.begin(), text.end(),
                                [](char c) { return static_cast<unsigned char>(c) >= 0x80; });
  if (bad == text.end()) return;
  const auto line = 1 + std::count(text.begin(), bad, '\n');
  throw ConfigError(source + ":" + std::to_string(line) +
                    ": a non-ASCII character (dppo config files are plain ASCII)");
}

}  // namespace dppo
