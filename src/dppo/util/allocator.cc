#include "dppo/util/allocator.h"

#include <malloc.h>

#include <climits>
#include <cstdlib>

namespace dppo {

void keep_freed_memory_for_reuse() {
  for (const char* name :
       {"GLIBC_TUNABLES", "MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_", "MALLOC_MMAP_MAX_"}) {
    if (std::getenv(name)) return;
  }
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  // blocks above that ceiling (a [24576, 512] activation is 50 MB) come from the heap too, not
  // from fresh pages at every minibatch (legged_gym-sized BM_Update: 3.9 M -> 0.4 M page faults,
  // 29 s -> 9 s of system time); a thread's arena that cannot grow falls back to the main one
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, INT_MAX);
}

}  // namespace dppo
