// Wall and CPU time of a phase of the process: the cores it kept busy on average (CPU seconds of
// every thread per wall second), which says how much a phase could gain by overlapping another.
#pragma once

#include <sys/resource.h>

#include <chrono>

namespace dppo {

// user + system seconds of every thread of this process so far
inline double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

struct PhaseClock {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  double cpu = process_cpu_seconds();
};

struct PhaseTime {
  double seconds = 0;
  double cores = 0;  // CPU seconds / wall seconds
};

inline PhaseTime between(const PhaseClock& start, const PhaseClock& end) {
  const double seconds = std::chrono::duration<double>(end.wall - start.wall).count();
  return {seconds, seconds > 0 ? (end.cpu - start.cpu) / seconds : 0.0};
}

}  // namespace dppo
