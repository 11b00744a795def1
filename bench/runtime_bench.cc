// Latency of one action of the dependency-free runtime for a legged_gym-sized actor
// (236 inputs incl. beta, [512, 256, 128], 12 actions), one core: median and p99.
//   build/bench/runtime_bench
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "dppo/runtime/policy_runtime.h"

namespace {

// A runtime file with random weights, in the documented format.
std::vector<uint8_t> random_policy_file(const std::vector<uint32_t>& widths) {
  std::vector<uint8_t> bytes(dppo::runtime::kMagic, dppo::runtime::kMagic + 8);
  const auto put = [&](const void* p, size_t n) {
    bytes.insert(bytes.end(), static_cast<const uint8_t*>(p), static_cast<const uint8_t*>(p) + n);
  };
  const uint32_t header[] = {dppo::runtime::kVersion, widths.front(), widths.back(),
                             widths.front() - 1, 0};
  put(header, sizeof header);
  const float action_limit = 0;  // unsquashed (a PPO policy)
  put(&action_limit, 4);
  const uint32_t layers = static_cast<uint32_t>(widths.size() - 1);
  put(&layers, 4);
  put(widths.data(), 4 * widths.size());
  std::mt19937 rng(1);
  std::normal_distribution<float> normal(0.f, 0.05f);
  size_t floats = 2 * widths.front();
  for (size_t l = 1; l < widths.size(); ++l) floats += widths[l] * (widths[l - 1] + 1);
  for (size_t i = 0; i < floats; ++i) {
    const float v = i < widths.front() ? 0.f : (i < 2 * widths.front() ? 1.f : normal(rng));
    put(&v, 4);
  }
  const uint32_t sum = dppo::runtime::fnv1a(bytes.data(), bytes.size());
  put(&sum, 4);
  return bytes;
}

}  // namespace

int main() {
  auto policy = dppo::runtime::Policy::from_bytes(random_policy_file({236, 512, 256, 128, 12}));
  std::vector<float> obs(policy.num_inputs(), 0.1f), action(policy.num_actions());
  std::vector<double> micros;
  for (int i = 0; i < 20000; ++i) {
    obs[i % obs.size()] += 0.001f;
    const auto start = std::chrono::steady_clock::now();
    policy.act(obs.data(), 0.5f, action.data());
    micros.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
            .count());
  }
  micros.erase(micros.begin(), micros.begin() + 1000);  // warm-up
  std::sort(micros.begin(), micros.end());
  std::printf(
      "runtime act() [236 -> 512 -> 256 -> 128 -> 12], %zu calls: median %.1f us, p99 "
      "%.1f us, max %.1f us (action[0] = %f)\n",
      micros.size(), micros[micros.size() / 2], micros[micros.size() * 99 / 100], micros.back(),
      action[0]);
  return 0;
}
