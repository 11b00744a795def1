// OpenBLAS 0.3.21 (Debian 12) does not recognise recent Intel CPUs and falls back to slow generic
// kernels; it reads OPENBLAS_CORETYPE only at load time. This picks the kernel for the CPU and
// re-executes the program once with it set. A value already in the environment is respected.
#pragma once

namespace dppo {

// The OpenBLAS core type for this CPU ("SkylakeX", "Haswell") or nullptr to leave the default.
const char* openblas_coretype_for_cpu();
// Sets OPENBLAS_CORETYPE and re-executes argv (returns only if nothing had to change).
void ensure_openblas_coretype(char** argv);

}  // namespace dppo
