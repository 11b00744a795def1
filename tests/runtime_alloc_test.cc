// act() of the runtime must not allocate: global operator new counts calls while a flag is set.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "dppo/runtime/policy_runtime.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<int> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace dppo {
namespace {

std::vector<uint8_t> small_policy_file() {
  // 3 observations (beta in column 1), one hidden layer of 4, 2 actions; all weights 0.5; a
  // version 1 file (no action limit field), which the runtime still reads
  std::vector<uint8_t> bytes(runtime::kMagic, runtime::kMagic + 8);
  const auto put = [&](const void* p, size_t n) {
    bytes.insert(bytes.end(), static_cast<const uint8_t*>(p), static_cast<const uint8_t*>(p) + n);
  };
  const uint32_t header[] = {1, 3, 2, 1, 0, 2, 3, 4, 2};
  put(header, sizeof header);
  std::vector<float> floats = {0, 0, 0, 1, 1, 1};
  floats.resize(floats.size() + 4 * 3 + 4 + 2 * 4 + 2, 0.5f);
  put(floats.data(), 4 * floats.size());
  const uint32_t sum = runtime::fnv1a(bytes.data(), bytes.size());
  put(&sum, 4);
  return bytes;
}

TEST(RuntimeAllocation, ActAllocatesNothingWithAnyKernel) {
  auto policy = runtime::Policy::from_bytes(small_policy_file());
  EXPECT_EQ(policy.kernel(), runtime::best_kernel());
  using runtime::Kernel;
  for (const Kernel kernel : {Kernel::kPortable, Kernel::kAvx2, Kernel::kAvx512}) {
    if (!runtime::cpu_runs(kernel)) {
      EXPECT_THROW(policy.use_kernel(kernel), std::invalid_argument);
      continue;
    }
    SCOPED_TRACE(static_cast<int>(kernel));
    policy.use_kernel(kernel);
    float obs[2] = {1.0f, -2.0f}, action[2];
    g_allocations = 0;
    g_counting = true;
    for (int i = 0; i < 100; ++i) policy.act(obs, 0.25f, action);
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0);
    // hand computation: x = [1, 0.25, -2]; hidden = elu(0.5 * (-0.75) + 0.5) = 0.125 each;
    // action = 0.5 * 4 * 0.125 + 0.5 = 0.75
    EXPECT_FLOAT_EQ(action[0], 0.75f);
    EXPECT_FLOAT_EQ(action[1], 0.75f);
  }
}

}  // namespace
}  // namespace dppo
