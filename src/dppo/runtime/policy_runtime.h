// dppo policy runtime: a header-only, dependency-free (C++17 standard library only) evaluator of an
// exported dppo policy, for a robot's real-time control loop. Loading allocates; act() does not.
//
// File format (little endian), written by `dppo export --format runtime`:
//   char[8]   magic "DPPOPOL\0"
//   uint32    version (3; versions 1, without action_limit, and 2, without the beta range and
//             metadata, are read too)
//   uint32    num_obs        observations the policy was trained on, beta included
//   uint32    num_actions
//   uint32    beta_column    index of beta among the num_obs observations
//   uint32    activation     0 = elu, 1 = relu, 2 = tanh
//   float32   action_limit   0 = the action is the last layer's output; > 0 = action_limit *
//                            tanh(output) (a SAC / DSAC policy)
//   float32   beta_min, beta_max   the beta range the policy was trained on (version 3)
//   uint32    metadata_size, char[metadata_size] metadata   JSON text (version 3): task, metric,
//                            sign convention and `deployment` (joint order, default pose, action
//                            scale, PD gains, control rate, observation layout), as exported
//   uint32    num_layers     L linear layers
//   uint32[L+1] widths       widths[0] = num_obs, widths[L] = num_actions
//   float32[num_obs] mean, float32[num_obs] scale   normalised obs = (obs - mean) * scale
//   per layer l: float32[widths[l+1] * widths[l]] weight (row-major, out x in),
//   float32[widths[l+1]] bias uint32    checksum       FNV-1a (32 bit) of every byte before it
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#endif

namespace dppo::runtime {

inline constexpr char kMagic[8] = {'D', 'P', 'P', 'O', 'P', 'O', 'L', '\0'};
inline constexpr uint32_t kVersion = 3;
inline constexpr uint32_t kMaxMetadata = 1u << 20;
inline constexpr uint32_t kMaxWidth = 1u << 16;
inline constexpr uint64_t kMaxParameters = 1ull << 28;

enum class Activation : uint32_t { kElu = 0, kRelu = 1, kTanh = 2 };

inline uint32_t fnv1a(const uint8_t* data, size_t size) {
  uint32_t hash = 2166136261u;
  for (size_t i = 0; i < size; ++i) hash = (hash ^ data[i]) * 16777619u;
  return hash;
}

// The dense layers: y[o] = bias[o] + sum_i w[o * in + i] * x[i] for o < n (w row-major, n x in).
// The fastest kernel the CPU runs is picked at load (AVX-512, AVX2 + FMA, or portable C++): no
// compiler flag is needed from the user's build. The vector kernels sum in another order (and
// with FMA), so they differ from the portable one by float rounding (tests: within 1e-5).
enum class Kernel { kPortable, kAvx2, kAvx512 };

namespace detail {

using DenseFn = void (*)(const float* w, const float* bias, const float* x, uint32_t in, uint32_t n,
                         float* y);

// eight independent partial sums, so that the compiler can keep them in one vector register
inline float dot_portable(const float* a, const float* b, uint32_t n) {
  float partial[8] = {};
  uint32_t i = 0;
  for (; i + 8 <= n; i += 8) {
    for (int k = 0; k < 8; ++k) partial[k] += a[i + k] * b[i + k];
  }
  float sum = 0.f;
  for (; i < n; ++i) sum += a[i] * b[i];
  for (float p : partial) sum += p;
  return sum;
}

inline void dense_portable(const float* w, const float* bias, const float* x, uint32_t in,
                           uint32_t n, float* y) {
  for (uint32_t o = 0; o < n; ++o) y[o] = bias[o] + dot_portable(w + size_t{o} * in, x, in);
}

#if defined(__GNUC__) && defined(__x86_64__)
#define DPPO_RUNTIME_X86 1

__attribute__((target("avx2,fma"))) inline float sum8(__m256 v) {
  const __m128 four = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  const __m128 two = _mm_add_ps(four, _mm_movehl_ps(four, four));
  return _mm_cvtss_f32(_mm_add_ss(two, _mm_shuffle_ps(two, two, 1)));
}

// Four rows at a time share each load of x; the last partial vector is a masked load.
__attribute__((target("avx2,fma"))) inline void dense_avx2(const float* w, const float* bias,
                                                           const float* x, uint32_t in, uint32_t n,
                                                           float* y) {
  const uint32_t full = in / 8 * 8, rest = in - full;
  alignas(32) int32_t lanes[8];
  for (uint32_t k = 0; k < 8; ++k) lanes[k] = k < rest ? -1 : 0;
  const __m256i mask = _mm256_load_si256(reinterpret_cast<const __m256i*>(lanes));
  uint32_t o = 0;
  for (; o + 4 <= n; o += 4) {
    const float* r = w + size_t{o} * in;
    __m256 a0 = _mm256_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
    for (uint32_t i = 0; i < full; i += 8) {
      const __m256 v = _mm256_loadu_ps(x + i);
      a0 = _mm256_fmadd_ps(_mm256_loadu_ps(r + i), v, a0);
      a1 = _mm256_fmadd_ps(_mm256_loadu_ps(r + in + i), v, a1);
      a2 = _mm256_fmadd_ps(_mm256_loadu_ps(r + 2 * in + i), v, a2);
      a3 = _mm256_fmadd_ps(_mm256_loadu_ps(r + 3 * in + i), v, a3);
    }
    if (rest) {
      const __m256 v = _mm256_maskload_ps(x + full, mask);
      a0 = _mm256_fmadd_ps(_mm256_maskload_ps(r + full, mask), v, a0);
      a1 = _mm256_fmadd_ps(_mm256_maskload_ps(r + in + full, mask), v, a1);
      a2 = _mm256_fmadd_ps(_mm256_maskload_ps(r + 2 * in + full, mask), v, a2);
      a3 = _mm256_fmadd_ps(_mm256_maskload_ps(r + 3 * in + full, mask), v, a3);
    }
    y[o] = bias[o] + sum8(a0);
    y[o + 1] = bias[o + 1] + sum8(a1);
    y[o + 2] = bias[o + 2] + sum8(a2);
    y[o + 3] = bias[o + 3] + sum8(a3);
  }
  for (; o < n; ++o) {
    const float* r = w + size_t{o} * in;
    __m256 a = _mm256_setzero_ps();
    for (uint32_t i = 0; i < full; i += 8) {
      a = _mm256_fmadd_ps(_mm256_loadu_ps(r + i), _mm256_loadu_ps(x + i), a);
    }
    if (rest) {
      a = _mm256_fmadd_ps(_mm256_maskload_ps(r + full, mask), _mm256_maskload_ps(x + full, mask),
                          a);
    }
    y[o] = bias[o] + sum8(a);
  }
}

// ELU in place with a vector exp (Cephes' expf polynomial after x = n ln 2 + r; relative error
// ~1e-7): std::expm1 on every negative input was a fifth of an action's time.
__attribute__((target("avx2,fma"))) inline __m256 exp_avx2(__m256 x) {
  x = _mm256_max_ps(_mm256_set1_ps(-87.f), x);  // max returns its second operand for NaN
  const __m256 n = _mm256_round_ps(_mm256_mul_ps(x, _mm256_set1_ps(1.44269504f)),
                                   _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m256 r = _mm256_fnmadd_ps(n, _mm256_set1_ps(0.693359375f), x);
  r = _mm256_fnmadd_ps(n, _mm256_set1_ps(-2.12194440e-4f), r);
  __m256 p = _mm256_set1_ps(1.9875691500e-4f);
  for (const float c :
       {1.3981999507e-3f, 8.3334519073e-3f, 4.1665795894e-2f, 1.6666665459e-1f, 5.0000001201e-1f}) {
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(c));
  }
  p = _mm256_fmadd_ps(_mm256_mul_ps(p, r), r, _mm256_add_ps(r, _mm256_set1_ps(1.f)));
  const __m256i bits =
      _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(n), _mm256_set1_epi32(127)), 23);
  return _mm256_mul_ps(p, _mm256_castsi256_ps(bits));
}

__attribute__((target("avx2,fma"))) inline void elu_avx2(float* y, uint32_t n) {
  uint32_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256 v = _mm256_loadu_ps(y + i);
    const __m256 negative = _mm256_sub_ps(exp_avx2(v), _mm256_set1_ps(1.f));
    _mm256_storeu_ps(
        y + i, _mm256_blendv_ps(negative, v, _mm256_cmp_ps(v, _mm256_setzero_ps(), _CMP_GT_OQ)));
  }
  for (; i < n; ++i) y[i] = y[i] > 0 ? y[i] : std::expm1(y[i]);
}

__attribute__((target("avx512f"))) inline void dense_avx512(const float* w, const float* bias,
                                                            const float* x, uint32_t in, uint32_t n,
                                                            float* y) {
  const uint32_t full = in / 16 * 16;
  const __mmask16 mask = static_cast<__mmask16>((1u << (in - full)) - 1);
  uint32_t o = 0;
  for (; o + 4 <= n; o += 4) {
    const float* r = w + size_t{o} * in;
    __m512 a0 = _mm512_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
    for (uint32_t i = 0; i < full; i += 16) {
      const __m512 v = _mm512_loadu_ps(x + i);
      a0 = _mm512_fmadd_ps(_mm512_loadu_ps(r + i), v, a0);
      a1 = _mm512_fmadd_ps(_mm512_loadu_ps(r + in + i), v, a1);
      a2 = _mm512_fmadd_ps(_mm512_loadu_ps(r + 2 * in + i), v, a2);
      a3 = _mm512_fmadd_ps(_mm512_loadu_ps(r + 3 * in + i), v, a3);
    }
    if (mask) {
      const __m512 v = _mm512_maskz_loadu_ps(mask, x + full);
      a0 = _mm512_fmadd_ps(_mm512_maskz_loadu_ps(mask, r + full), v, a0);
      a1 = _mm512_fmadd_ps(_mm512_maskz_loadu_ps(mask, r + in + full), v, a1);
      a2 = _mm512_fmadd_ps(_mm512_maskz_loadu_ps(mask, r + 2 * in + full), v, a2);
      a3 = _mm512_fmadd_ps(_mm512_maskz_loadu_ps(mask, r + 3 * in + full), v, a3);
    }
    y[o] = bias[o] + _mm512_reduce_add_ps(a0);
    y[o + 1] = bias[o + 1] + _mm512_reduce_add_ps(a1);
    y[o + 2] = bias[o + 2] + _mm512_reduce_add_ps(a2);
    y[o + 3] = bias[o + 3] + _mm512_reduce_add_ps(a3);
  }
  for (; o < n; ++o) {
    const float* r = w + size_t{o} * in;
    __m512 a = _mm512_setzero_ps();
    for (uint32_t i = 0; i < full; i += 16) {
      a = _mm512_fmadd_ps(_mm512_loadu_ps(r + i), _mm512_loadu_ps(x + i), a);
    }
    if (mask) {
      a = _mm512_fmadd_ps(_mm512_maskz_loadu_ps(mask, r + full),
                          _mm512_maskz_loadu_ps(mask, x + full), a);
    }
    y[o] = bias[o] + _mm512_reduce_add_ps(a);
  }
}
#endif

inline bool cpu_runs(Kernel kernel) {
  if (kernel == Kernel::kPortable) return true;
#ifdef DPPO_RUNTIME_X86
  __builtin_cpu_init();
  if (kernel == Kernel::kAvx2) {
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  }
  return __builtin_cpu_supports("avx512f");
#else
  return false;
#endif
}

inline DenseFn dense_kernel(Kernel kernel) {
#ifdef DPPO_RUNTIME_X86
  if (kernel == Kernel::kAvx512) return dense_avx512;
  if (kernel == Kernel::kAvx2) return dense_avx2;
#endif
  return dense_portable;
}

}  // namespace detail

// Whether this CPU (and this build's compiler) runs `kernel`.
inline bool cpu_runs(Kernel kernel) { return detail::cpu_runs(kernel); }

// The fastest kernel this CPU runs.
inline Kernel best_kernel() {
  for (Kernel k : {Kernel::kAvx512, Kernel::kAvx2}) {
    if (cpu_runs(k)) return k;
  }
  return Kernel::kPortable;
}

class Policy {
 public:
  // Parses a runtime file's bytes; throws std::runtime_error saying what is wrong.
  static Policy from_bytes(const std::vector<uint8_t>& bytes) { return Policy(bytes); }
  static Policy load(const std::string& path) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error)) {  // a FIFO would block, a directory throw
      throw std::runtime_error(path + (std::filesystem::exists(path, error)
                                           ? ": not a regular file"
                                           : ": cannot open policy file (not found)"));
    }
    std::ifstream file(path, std::ios::binary);
    if (!file) throw std::runtime_error(path + ": cannot open policy file");
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)),
                               std::istreambuf_iterator<char>());
    try {
      return Policy(bytes);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(path + ": " + e.what());
    }
  }

  uint32_t num_obs() const { return widths_.front(); }
  uint32_t num_actions() const { return widths_.back(); }
  uint32_t beta_column() const { return beta_column_; }
  // Observations the caller passes: all but beta, in training order.
  uint32_t num_inputs() const { return num_obs() - 1; }
  // The beta range the policy was trained on; a beta outside it extrapolates (files before
  // version 3 do not say: has_beta_range() is false and every beta is in range).
  bool has_beta_range() const { return has_beta_range_; }
  float beta_min() const { return beta_min_; }
  float beta_max() const { return beta_max_; }
  bool in_beta_range(float beta) const {
    return !has_beta_range_ || (beta >= beta_min_ && beta <= beta_max_);
  }
  // The export's metadata as JSON text (empty before version 3).
  const std::string& metadata() const { return metadata_; }

  // The dense-layer kernel act() uses: best_kernel() from the load on; another one the CPU runs
  // may be chosen (tests, benchmarks). Throws std::invalid_argument for one it does not run.
  Kernel kernel() const { return kernel_; }
  void use_kernel(Kernel kernel) {
    if (!cpu_runs(kernel)) throw std::invalid_argument("this CPU does not run that kernel");
    kernel_ = kernel;
    dense_ = detail::dense_kernel(kernel);
  }

  // Deterministic action for `obs` (num_inputs() values, beta left out) at risk parameter `beta`.
  // Writes num_actions() values; no allocation.
  void act(const float* obs, float beta, float* action) {
    float* x = a_.data();
    for (uint32_t i = 0, j = 0; i < num_obs(); ++i) {
      const float raw = i == beta_column_ ? beta : obs[j++];
      x[i] = (raw - mean_[i]) * scale_[i];
    }
    const float* w = params_.data();
    float* out = b_.data();
    const size_t layers = widths_.size() - 1;
    for (size_t l = 0; l < layers; ++l) {
      const uint32_t in = widths_[l], n = widths_[l + 1];
      const float* bias = w + static_cast<size_t>(n) * in;
      dense_(w, bias, x, in, n, out);
      if (l + 1 < layers) activate(out, n);
      w = bias + n;
      std::swap(x, out);
    }
    for (uint32_t i = 0; i < num_actions(); ++i) {
      action[i] = action_limit_ > 0 ? action_limit_ * std::tanh(x[i]) : x[i];
    }
  }

 private:
  explicit Policy(const std::vector<uint8_t>& bytes) {
    Reader r{bytes};
    if (bytes.size() < sizeof kMagic + 4 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
      throw std::runtime_error("not a dppo runtime policy (bad magic)");
    }
    r.offset = sizeof kMagic;
    const uint32_t version = r.u32();
    if (version < 1 || version > kVersion) {
      throw std::runtime_error("unsupported runtime policy version " + std::to_string(version) +
                               " (this runtime reads versions 1 to " + std::to_string(kVersion) +
                               ")");
    }
    const uint32_t num_obs = r.u32(), num_actions = r.u32();
    beta_column_ = r.u32();
    const uint32_t activation = r.u32();
    if (activation > 2) throw std::runtime_error("unknown activation code");
    if (version >= 2) {
      action_limit_ = r.f32();
      if (!(action_limit_ >= 0 && action_limit_ <= 1e8f)) {
        throw std::runtime_error("action limit is negative, not finite or beyond 1e8");
      }
    }
    if (version >= 3) read_range_and_metadata(r);
    const uint32_t layers = r.u32();
    activation_ = static_cast<Activation>(activation);
    if (layers < 1 || layers > 64) throw std::runtime_error("layer count out of range");
    uint64_t parameters = 0;
    uint32_t widest = 0;
    for (uint32_t l = 0; l <= layers; ++l) {
      const uint32_t w = r.u32();
      if (w < 1 || w > kMaxWidth) throw std::runtime_error("layer width out of range");
      if (l > 0) parameters += static_cast<uint64_t>(w) * (widths_.back() + 1);
      widths_.push_back(w);
      widest = std::max(widest, w);
      if (parameters > kMaxParameters) throw std::runtime_error("too many parameters");
    }
    if (widths_.front() != num_obs || widths_.back() != num_actions || num_obs < 2 ||
        beta_column_ >= num_obs) {
      throw std::runtime_error("inconsistent header (widths, observations, beta column)");
    }
    const uint64_t expected = r.offset + 4ull * (2ull * num_obs + parameters) + 4;
    if (bytes.size() != expected) {
      throw std::runtime_error("file size " + std::to_string(bytes.size()) + " bytes, expected " +
                               std::to_string(expected) + " (truncated or padded)");
    }
    uint32_t stored;
    std::memcpy(&stored, bytes.data() + bytes.size() - 4, 4);
    if (stored != fnv1a(bytes.data(), bytes.size() - 4)) {
      throw std::runtime_error("checksum mismatch (corrupted file)");
    }
    mean_ = r.floats(num_obs);
    scale_ = r.floats(num_obs);
    params_ = r.floats(static_cast<size_t>(parameters));
    require_bounded(mean_, "normaliser mean");
    require_bounded(scale_, "normaliser scale");
    require_bounded(params_, "parameter");
    a_.assign(widest, 0.f);
    b_.assign(widest, 0.f);
  }

  struct Reader {
    const std::vector<uint8_t>& bytes;
    size_t offset = 0;
    uint32_t u32() {
      if (offset + 4 > bytes.size()) throw std::runtime_error("truncated header");
      uint32_t v;
      std::memcpy(&v, bytes.data() + offset, 4);
      offset += 4;
      return v;
    }
    float f32() {
      const uint32_t bits = u32();
      float v;
      std::memcpy(&v, &bits, 4);
      return v;
    }
    std::vector<float> floats(size_t n) {
      std::vector<float> v(n);
      std::memcpy(v.data(), bytes.data() + offset, 4 * n);  // size checked by the caller
      offset += 4 * n;
      return v;
    }
  };

  void read_range_and_metadata(Reader& r) {
    beta_min_ = r.f32();
    beta_max_ = r.f32();
    if (!(std::isfinite(beta_min_) && std::isfinite(beta_max_) && beta_min_ <= beta_max_)) {
      throw std::runtime_error("beta range is not finite or empty");
    }
    has_beta_range_ = true;
    const uint32_t size = r.u32();
    if (size > kMaxMetadata || r.offset + size > r.bytes.size()) {
      throw std::runtime_error("metadata size out of range (truncated header)");
    }
    metadata_.assign(reinterpret_cast<const char*>(r.bytes.data() + r.offset), size);
    r.offset += size;
  }

  void activate(float* y, uint32_t n) const {
#ifdef DPPO_RUNTIME_X86
    if (activation_ == Activation::kElu && kernel_ != Kernel::kPortable) {
      return detail::elu_avx2(y, n);  // AVX-512 CPUs run AVX2 too
    }
#endif
    for (uint32_t i = 0; i < n; ++i) y[i] = activate(y[i]);
  }

  float activate(float x) const {
    switch (activation_) {
      case Activation::kElu:
        return x > 0 ? x : std::expm1(x);
      case Activation::kRelu:
        return x > 0 ? x : 0.f;
      case Activation::kTanh:
        return std::tanh(x);
    }
    return x;
  }

  std::vector<uint32_t> widths_;
  uint32_t beta_column_ = 0;
  Activation activation_ = Activation::kElu;
  float action_limit_ = 0;  // > 0: actions squashed to [-limit, limit]
  bool has_beta_range_ = false;
  float beta_min_ = 0, beta_max_ = 0;
  std::string metadata_;
  // Values a trained policy never holds (non-finite, or beyond +-1e8, which would overflow
  // activations to inf) mean a damaged or forged file.
  static void require_bounded(const std::vector<float>& values, const char* what) {
    for (size_t i = 0; i < values.size(); ++i) {
      if (!(std::abs(values[i]) <= 1e8f)) {
        throw std::runtime_error(std::string(what) + " [" + std::to_string(i) +
                                 "] is not finite or beyond +-1e8");
      }
    }
  }

  std::vector<float> mean_, scale_, params_;
  std::vector<float> a_, b_;  // ping-pong activations, sized once
  Kernel kernel_ = best_kernel();
  detail::DenseFn dense_ = detail::dense_kernel(kernel_);
};

}  // namespace dppo::runtime
