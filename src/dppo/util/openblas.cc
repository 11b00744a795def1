#include "dppo/util/openblas.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace dppo {

const char* openblas_coretype_for_cpu() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("flags", 0) != 0) continue;
    std::istringstream words(line);
    bool avx2 = false, avx512f = false, avx512bw = false, avx512vl = false;
    for (std::string w; words >> w;) {
      avx2 |= w == "avx2";
      avx512f |= w == "avx512f";
      avx512bw |= w == "avx512bw";
      avx512vl |= w == "avx512vl";
    }
    if (avx512f && avx512bw && avx512vl) return "SkylakeX";
    if (avx2) return "Haswell";
    return nullptr;
  }
  return nullptr;
}

void ensure_openblas_coretype(char** argv) {
  if (std::getenv("OPENBLAS_CORETYPE") || std::getenv("DPPO_OPENBLAS_CONFIGURED")) return;
  const char* coretype = openblas_coretype_for_cpu();
  setenv("DPPO_OPENBLAS_CONFIGURED", "1", 1);
  if (!coretype) return;
  setenv("OPENBLAS_CORETYPE", coretype, 1);
  execv("/proc/self/exe", argv);
  // exec failed: carry on with the default kernels
}

}  // namespace dppo
