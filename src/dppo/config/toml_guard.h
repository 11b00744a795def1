// Text that Debian 12's toml++ (3.3.0) must not be given: a non-ASCII character where its parser
// tests for Unicode whitespace reaches TOML_UNREACHABLE, i.e. undefined behaviour (upstream
// marzer/tomlplusplus#190 and #295; fuzz/config_fuzz.cc found it in keys, values and broken
// strings). Refusing only what sits outside strings and comments needs toml++'s own idea of
// where a string starts, which differs on malformed input, so dppo configs are plain ASCII:
// no key or value needs more (paths in `base` included, with a clear error if not).
#pragma once

#include <toml++/toml.h>

#include <string>
#include <string_view>

namespace dppo {

// A key or table header of very many dotted parts makes toml++ recurse once per part until the
// stack overflows (30,000 parts, about 60 KB, crash it): a line with more than kMaxKeyParts dots
// that start a key part (a dot before a letter, an underscore or a quote; not 1.5) is refused.
inline constexpr int kMaxKeyParts = 64;

// Throws ConfigError "SOURCE:LINE: ..." at the first byte >= 0x80, or at the first line with more
// than kMaxKeyParts key-part dots.
void check_toml_text(std::string_view text, const std::string& source);

// check_toml_text, then toml++'s parse; a syntax error is ConfigError "SOURCE:LINE: invalid
// TOML: ..." (every TOML file dppo reads: configs, timelines, routes).
toml::table parse_toml(std::string_view text, const std::string& source);

}  // namespace dppo
