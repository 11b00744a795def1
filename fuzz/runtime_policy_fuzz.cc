// libFuzzer target: the dependency-free runtime loader (src/dppo/runtime/policy_runtime.h) on
// arbitrary bytes. A file it accepts must also run: one act() on zero observations.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "dppo/runtime/policy_runtime.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> bytes(data, data + size);
  try {
    auto policy = dppo::runtime::Policy::from_bytes(bytes);
    std::vector<float> obs(policy.num_obs() - 1, 0.0f), action(policy.num_actions());
    policy.act(obs.data(), 0.0f, action.data());
  } catch (const std::runtime_error&) {
    // rejected with a message: what a damaged file must get
  }
  return 0;
}
