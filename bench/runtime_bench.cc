// Latency of one action of the dependency-free runtime for a legged_gym-sized actor
// (236 inputs incl. beta, [512, 256, 128], 12 actions), one core: median and p99, beside two
// references timed the same way that no kernel can beat: reading the weights' bytes once
// (the memory floor of the median) and arithmetic on registers alone for about as long as an
// action (what the machine's interrupts and the hypervisor add to the tail).
//   taskset -c 1 build/bench/runtime_bench [POLICY.bin]   (an export; default: random weights)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

#include "dppo/export/exported_policy.h"
#include "dppo/runtime/policy_runtime.h"

namespace {

// The dense layers' weights and biases for layer widths `widths`.
size_t layer_floats(const std::vector<uint32_t>& widths) {
  size_t floats = 0;
  for (size_t l = 1; l < widths.size(); ++l) floats += widths[l] * (widths[l - 1] + 1);
  return floats;
}

// A policy of layer widths `widths` with random weights, written by the exporter's own writer
// (write_runtime_file) and read back as the runtime reads an export: the bench follows the format
// wherever it goes.
dppo::runtime::Policy random_policy(const std::vector<uint32_t>& widths) {
  dppo::ExportedPolicy policy;
  policy.num_obs = widths.front();
  policy.num_actions = widths.back();
  policy.beta_column = widths.front() - 1;
  policy.activation = "elu";
  policy.beta_min = -1.5, policy.beta_max = 1.5;
  policy.mean.assign(widths.front(), 0.f);
  policy.scale.assign(widths.front(), 1.f);
  std::mt19937 rng(1);
  std::normal_distribution<float> normal(0.f, 0.05f);
  for (size_t l = 1; l < widths.size(); ++l) {
    dppo::DenseLayer layer{widths[l - 1], widths[l], {}, {}};
    for (size_t i = 0; i < widths[l] * widths[l - 1]; ++i) layer.weight.push_back(normal(rng));
    for (size_t i = 0; i < widths[l]; ++i) layer.bias.push_back(normal(rng));
    policy.actor.push_back(std::move(layer));
  }
  const auto path = std::filesystem::temp_directory_path() / "dppo_runtime_bench.bin";
  dppo::write_runtime_file(policy, path.string());
  std::ifstream file(path, std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)), {});
  std::filesystem::remove(path);
  return dppo::runtime::Policy::from_bytes(bytes);
}

// Latency of `call` over 20,000 calls, the first 1,000 a warm-up: median, p90, p99, max.
template <typename Call>
void time_calls(const char* name, Call call) {
  std::vector<double> micros;
  float result = 0;
  for (int i = 0; i < 20000; ++i) {
    const auto start = std::chrono::steady_clock::now();
    result += call(i);
    micros.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
            .count());
  }
  micros.erase(micros.begin(), micros.begin() + 1000);
  std::sort(micros.begin(), micros.end());
  const auto at = [&](double q) { return micros[static_cast<size_t>(q * (micros.size() - 1))]; };
  std::printf("  %-13s median %6.1f us, p90 %6.1f, p99 %6.1f, max %7.1f (result %g)\n", name,
              at(0.5), at(0.9), at(0.99), micros.back(), result);
}

void time_kernel(dppo::runtime::Policy& policy, dppo::runtime::Kernel kernel, const char* name) {
  policy.use_kernel(kernel);
  std::vector<float> obs(policy.num_inputs(), 0.1f), action(policy.num_actions());
  time_calls(name, [&](int i) {
    obs[i % obs.size()] += 0.001f;
    policy.act(obs.data(), 0.5f, action.data());
    return action[0];
  });
}

// The references: the sum of `floats` floats (as many as the weights), and `steps` rounds of
// eight independent multiply-adds on registers.
void time_references(size_t floats, int steps) {
  std::vector<float> weights(floats, 1e-3f);
  time_calls("read weights", [&](int i) {
    weights[i % floats] += 1e-9f;
    float lanes[16] = {};
    for (size_t k = 0; k + 16 <= floats; k += 16) {
      for (int l = 0; l < 16; ++l) lanes[l] += weights[k + l];
    }
    return std::accumulate(lanes, lanes + 16, 0.f);
  });
  time_calls("registers", [&](int i) {
    float acc[8];
    for (int l = 0; l < 8; ++l) acc[l] = 1.f + 1e-7f * (i + l);
    for (int k = 0; k < steps; ++k) {
      for (int l = 0; l < 8; ++l) acc[l] = acc[l] * 0.9999f + 1e-4f;
    }
    return std::accumulate(acc, acc + 8, 0.f);
  });
}

// A random policy of the rough task's widths, or the runtime file named on the command line.
int run(int argc, char** argv) {
  using dppo::runtime::Kernel;
  const std::vector<uint32_t> widths = {236, 512, 256, 128, 12};
  auto policy = argc > 1 ? dppo::runtime::Policy::load(argv[1]) : random_policy(widths);
  const size_t weights = argc > 1 ? std::filesystem::file_size(argv[1]) / 4 : layer_floats(widths);
  std::printf("runtime act() [%s: %u inputs + beta -> %u actions], 19,000 timed calls per kernel\n",
              argc > 1 ? argv[1] : "236 -> 512 -> 256 -> 128 -> 12, ELU", policy.num_inputs(),
              policy.num_actions());
  const std::pair<Kernel, const char*> kernels[] = {
      {Kernel::kPortable, "portable"}, {Kernel::kAvx2, "avx2"}, {Kernel::kAvx512, "avx512"}};
  for (const auto& [kernel, name] : kernels) {
    if (dppo::runtime::cpu_runs(kernel)) time_kernel(policy, kernel, name);
  }
  std::printf("references (%.2f MB of weights):\n", 4e-6 * weights);
  time_references(weights, 6000);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "runtime_bench: error: %s\n", e.what());
    return 1;
  }
}
