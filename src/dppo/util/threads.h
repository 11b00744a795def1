// Thread counts in configs and options, where 0 means "this process's share of the cores".
#pragma once

#include <algorithm>
#include <cstdlib>
#include <thread>

namespace dppo {

// `threads` if positive, else the cores divided among the local ranks (LOCAL_WORLD_SIZE, which
// `dppo train --nproc N` sets, as torchrun does). LibTorch's own default is not that (it counts
// physical cores: 1 of 2 on a 2-vCPU machine), so 0 is resolved here, once for both thread pools.
inline int resolve_threads(int threads) {
  if (threads > 0) return threads;
  const char* local_ranks = std::getenv("LOCAL_WORLD_SIZE");
  const int ranks = local_ranks ? std::max(1, std::atoi(local_ranks)) : 1;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / ranks);
}

}  // namespace dppo
