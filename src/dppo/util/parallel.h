// Data-parallel loops on LibTorch's intra-op threads, for the kernels written here (losses,
// sorts, distortions over many rows).
#pragma once

#include <cstdint>
#include <functional>

namespace dppo {

// Calls f(chunk_begin, chunk_end) over [begin, end) split among torch::get_num_threads()
// threads, chunks of at least `grain` items (one call when the range is smaller), as
// at::parallel_for does. Why not at::parallel_for itself: it is a header template whose OpenMP
// team exists only in files compiled with -fopenmp, and LibTorch's CMake config does not add it,
// so in the rest of this project it silently runs on one thread. This one file is compiled with
// OpenMP (CMakeLists.txt). Exceptions from f are rethrown here.
void parallel_for(int64_t begin, int64_t end, int64_t grain,
                  const std::function<void(int64_t, int64_t)>& f);

}  // namespace dppo
