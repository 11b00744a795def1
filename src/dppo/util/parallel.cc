// Compiled with OpenMP and without the precompiled header (see parallel.h and CMakeLists.txt).
#include "dppo/util/parallel.h"

#include <ATen/Parallel.h>

#ifndef _OPENMP
#error "parallel.cc must be compiled with OpenMP, or at::parallel_for runs serially"
#endif

namespace dppo {

void parallel_for(int64_t begin, int64_t end, int64_t grain,
                  const std::function<void(int64_t, int64_t)>& f) {
  at::parallel_for(begin, end, grain, f);
}

}  // namespace dppo
