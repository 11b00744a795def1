#include "dppo/config/toml_guard.h"

#include <algorithm>
#include <cctype>

#include "dppo/util/field.h"

namespace dppo {

void check_toml_text(std::string_view text, const std::string& source) {
  const auto bad = std::find_if(text.begin(), text.end(),
                                [](char c) { return static_cast<unsigned char>(c) >= 0x80; });
  if (bad != text.end()) {
    const auto line = 1 + std::count(text.begin(), bad, '\n');
    throw ConfigError(source + ":" + std::to_string(line) +
                      ": a non-ASCII character (dppo config files are plain ASCII)");
  }
  int line = 1, parts = 0;
  for (size_t k = 0; k < text.size(); ++k) {
    if (text[k] == '\n') {
      ++line, parts = 0;
    } else if (text[k] == '.' && k + 1 < text.size() &&
               (std::isalpha(static_cast<unsigned char>(text[k + 1])) || text[k + 1] == '_' ||
                text[k + 1] == '"' || text[k + 1] == '\'') &&
               ++parts > kMaxKeyParts) {
      throw ConfigError(source + ":" + std::to_string(line) + ": a key of more than " +
                        std::to_string(kMaxKeyParts) + " dotted parts");
    }
  }
}

toml::table parse_toml(std::string_view text, const std::string& source) {
  check_toml_text(text, source);
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(source + ":" + std::to_string(e.source().begin.line) +
                      ": invalid TOML: " + std::string(e.description()));
  }
}

}  // namespace dppo
