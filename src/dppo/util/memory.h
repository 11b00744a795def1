// What the machine can give: a request for memory checked before it is allocated, so that a
// batch too large for the machine is a clear error instead of an allocation failure or the
// kernel's OOM killer minutes later.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace dppo {

// MemAvailable of /proc/meminfo in bytes (nullopt where there is none).
std::optional<int64_t> available_memory_bytes();

// Throws std::invalid_argument "WHAT: N x B bytes need about X GiB; this machine has Y GiB
// available" when count x bytes_each exceeds the available memory (no-op where it is unknown).
void check_memory(const std::string& what, int64_t count, int64_t bytes_each);

}  // namespace dppo
