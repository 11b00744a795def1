// libFuzzer target: the sealed-file check that guards every checkpoint (src/dppo/util/files.cc)
// on arbitrary bytes: it must reject or return the payload, never crash or read out of bounds.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "dppo/util/files.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const std::string payload = dppo::unseal(bytes, "fuzz.pt");
    if (dppo::seal(payload) != bytes) __builtin_trap();  // accepted: it must round-trip
  } catch (const std::runtime_error&) {
  }
  return 0;
}
