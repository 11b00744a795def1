#include "dppo/distributed/world.h"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <charconv>
#include <cstdlib>
#include <stdexcept>

namespace dppo {

namespace {

long parse_integer(const char* name, const char* text, long lo, long hi, const char* expected) {
  const std::string value(text);
  long parsed = 0;
  const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), parsed);
  if (value.empty() || error != std::errc() || end != value.data() + value.size() || parsed < lo ||
      parsed > hi) {
    throw std::invalid_argument(std::string(name) + "='" + value + "': expected " + expected);
  }
  return parsed;
}

}  // namespace

World world_from_environment(const std::function<const char*(const char*)>& getenv_fn) {
  World world;
  const char* rank = getenv_fn("RANK");
  const char* size = getenv_fn("WORLD_SIZE");
  if (!rank && !size) return world;
  if (!rank || !size) {
    throw std::invalid_argument(std::string(rank ? "WORLD_SIZE" : "RANK") +
                                " is not set: a distributed run needs both RANK and WORLD_SIZE");
  }
  world.size = static_cast<int>(
      parse_integer("WORLD_SIZE", size, 1, 1 << 16, "the number of processes (1 or more)"));
  world.rank = static_cast<int>(
      parse_integer("RANK", rank, 0, world.size - 1, "an integer in [0, WORLD_SIZE)"));
  if (const char* local = getenv_fn("LOCAL_RANK")) {
    world.local_rank = static_cast<int>(
        parse_integer("LOCAL_RANK", local, 0, world.size - 1, "an integer in [0, WORLD_SIZE)"));
  } else {
    world.local_rank = world.rank;
  }
  if (world.size == 1) return world;
  const char* addr = getenv_fn("MASTER_ADDR");
  const char* port = getenv_fn("MASTER_PORT");
  if (!addr || !*addr) {
    throw std::invalid_argument("MASTER_ADDR is not set: the host of rank 0 (e.g. 10.0.0.1)");
  }
  if (!port)
    throw std::invalid_argument("MASTER_PORT is not set: a free TCP port on rank 0's host");
  world.master_addr = addr;
  world.master_port =
      static_cast<uint16_t>(parse_integer("MASTER_PORT", port, 1, 65535, "a TCP port (1-65535)"));
  return world;
}

uint64_t rank_seed(uint64_t seed, int rank) {
  if (rank == 0) return seed;
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * static_cast<uint64_t>(rank);  // splitmix64
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

uint16_t free_local_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("cannot open a socket to find a free port");
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  const bool ok = bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0 &&
                  getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0;
  close(fd);
  if (!ok) throw std::runtime_error("cannot find a free TCP port on this host");
  return ntohs(address.sin_port);
}

}  // namespace dppo
