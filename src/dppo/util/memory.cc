#include "dppo/util/memory.h"

#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace dppo {

std::optional<int64_t> available_memory_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  int64_t kib = 0;
  std::string unit;
  while (meminfo >> key >> kib >> unit) {
    if (key == "MemAvailable:") return kib * 1024;
  }
  return std::nullopt;
}

void check_memory(const std::string& what, int64_t count, int64_t bytes_each) {
  const auto available = available_memory_bytes();
  if (!available || count <= 0 || bytes_each <= 0) return;
  const double need = static_cast<double>(count) * static_cast<double>(bytes_each);
  if (need <= static_cast<double>(*available)) return;
  constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
  std::ostringstream m;
  m << std::fixed << std::setprecision(1) << what << ": " << count << " x " << bytes_each
    << " bytes need about " << need / kGiB << " GiB; this machine has " << *available / kGiB
    << " GiB available";
  throw std::invalid_argument(m.str());
}

}  // namespace dppo
