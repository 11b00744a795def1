#include "dppo/util/allocator.h"

#include <malloc.h>

#include <climits>
#include <cstdlib>

namespace dppo {

void keep_freed_memory_for_reuse() {
  for (const char* name : {"GLIBC_TUNABLES", "MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_"}) {
    if (std::getenv(name)) return;
  }
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, INT_MAX);
}

}  // namespace dppo
