// The phase clock behind the metrics' collect_cores / update_cores.
#include "dppo/util/cpu_time.h"

#include <gtest/gtest.h>

namespace dppo {
namespace {

TEST(CpuTime, CoresAreCpuSecondsPerWallSecond) {
  PhaseClock start, end;
  end.wall = start.wall + std::chrono::seconds(2);
  end.cpu = start.cpu + 3.0;
  const PhaseTime phase = between(start, end);
  EXPECT_DOUBLE_EQ(phase.seconds, 2.0);
  EXPECT_DOUBLE_EQ(phase.cores, 1.5);
  EXPECT_EQ(between(start, start).cores, 0.0);  // no wall time: no division by zero
}

// one spinning thread keeps at most one core busy (rusage counts in microseconds, or in ticks of a
// few ms on some kernels: 0.2 s of spinning bounds that error by a few percent)
TEST(CpuTime, OneSpinningThreadUsesAtMostOneCore) {
  const PhaseClock start;
  while (std::chrono::steady_clock::now() - start.wall < std::chrono::milliseconds(200)) {
  }
  const PhaseTime phase = between(start, PhaseClock{});
  EXPECT_GT(phase.cores, 0.0);
  EXPECT_LE(phase.cores, 1.1);
}

}  // namespace
}  // namespace dppo
