// dppo policy runtime: a header-only, dependency-free (C++17 standard library only) evaluator of an
// exported dppo policy, for a robot's real-time control loop. Loading allocates; act() does not.
//
// File format (little endian), written by `dppo export --format runtime`:
//   char[8]   magic "DPPOPOL\0"
//   uint32    version (2; version 1 files, without action_limit, are read too)
//   uint32    num_obs        observations the policy was trained on, beta included
//   uint32    num_actions
//   uint32    beta_column    index of beta among the num_obs observations
//   uint32    activation     0 = elu, 1 = relu, 2 = tanh
//   float32   action_limit   0 = the action is the last layer's output; > 0 = action_limit *
//                            tanh(output) (a SAC / DSAC policy)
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

namespace dppo::runtime {

inline constexpr char kMagic[8] = {'D', 'P', 'P', 'O', 'P', 'O', 'L', '\0'};
inline constexpr uint32_t kVersion = 2;
inline constexpr uint32_t kMaxWidth = 1u << 16;
inline constexpr uint64_t kMaxParameters = 1ull << 28;

enum class Activation : uint32_t { kElu = 0, kRelu = 1, kTanh = 2 };

inline uint32_t fnv1a(const uint8_t* data, size_t size) {
  uint32_t hash = 2166136261u;
  for (size_t i = 0; i < size; ++i) hash = (hash ^ data[i]) * 16777619u;
  return hash;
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
      for (uint32_t o = 0; o < n; ++o) {
        const float sum = bias[o] + dot(w + static_cast<size_t>(o) * in, x, in);
        out[o] = l + 1 < layers ? activate(sum) : sum;
      }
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

  // eight independent partial sums, so that the compiler can keep them in one vector register
  static float dot(const float* a, const float* b, uint32_t n) {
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
};

}  // namespace dppo::runtime
