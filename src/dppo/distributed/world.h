// Where this process stands in a training run spread over processes and machines, read like
// torchrun's: RANK, WORLD_SIZE, LOCAL_RANK, MASTER_ADDR, MASTER_PORT. Without RANK and
// WORLD_SIZE a process trains alone.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <functional>
#include <string>

namespace dppo {

struct World {
  int rank = 0;
  int size = 1;
  int local_rank = 0;
  std::string master_addr = "127.0.0.1";  // rank 0's host: the rendezvous (TCPStore) runs there
  uint16_t master_port = 29500;
  bool alone() const { return size == 1; }
};

// The world the environment describes (`getenv` by default); throws std::invalid_argument naming
// the variable and what was expected for a missing or malformed one.
World world_from_environment(const std::function<const char*(const char*)>& getenv_fn =
                                 [](const char* name) { return std::getenv(name); });

// The seed of rank `rank`'s random streams: `seed` itself for rank 0 (a run alone is unchanged),
// a well-mixed other one for every other rank.
uint64_t rank_seed(uint64_t seed, int rank);

// A TCP port that is free on this host now (the OS's pick), for a rendezvous of local processes.
uint16_t free_local_port();

}  // namespace dppo
