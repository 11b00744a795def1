// libFuzzer target: the config parser (config/config_file.cc) on arbitrary text. Every input
// is either rejected with a ConfigError (any other exception escapes and is a finding) or
// accepted; an accepted config written out by to_toml must read back to the same config.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "dppo/config/config_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  dppo::TrainConfig config;
  try {
    dppo::apply_config_text(config, text, "fuzz.toml");
    dppo::validate(config);
  } catch (const dppo::ConfigError&) {
    return 0;
  }
  const std::string written = dppo::to_toml(config);
  dppo::TrainConfig again;
  dppo::apply_config_text(again, written, "written.toml");
  dppo::validate(again);
  if (dppo::to_toml(again) != written) __builtin_trap();
  return 0;
}
