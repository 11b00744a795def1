// Wall-clock helpers of the MuJoCo benchmarks: elapsed seconds, and the clock MuJoCo's own timers
// read (mjcb_time = clock_us gives mjData::timer its collision and solver shares).
#pragma once

#include <mujoco/mujoco.h>

#include <chrono>

namespace dppo::bench {

using Clock = std::chrono::steady_clock;

inline double seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

inline mjtNum clock_us() {
  return std::chrono::duration<double, std::micro>(Clock::now().time_since_epoch()).count();
}

}  // namespace dppo::bench
