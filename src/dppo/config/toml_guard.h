// Text that Debian 12's toml++ (3.3.0) must not be given: a non-ASCII character where its parser
// tests for Unicode whitespace reaches TOML_UNREACHABLE, i.e. undefined behaviour (upstream
// marzer/tomlplusplus#190 and #295; fuzz/config_fuzz.cc found it in keys, values and broken
// strings). Refusing only what sits outside strings and comments needs toml++'s own idea of
// where a string starts, which differs on malformed input, so dppo configs are plain ASCII:
// no key or value needs more (paths in `base` included, with a clear error if not).
#pragma once

#include <string>
#include <string_view>

namespace dppo {

// Throws ConfigError "SOURCE:LINE: ..." at the first byte >= 0x80.
void check_toml_text(std::string_view text, const std::string& source);

}  // namespace dppo
