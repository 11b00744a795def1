// Thread counts of 0 ("every core") resolve to the cores, for the env pool and for LibTorch;
// the project's own row kernels run on LibTorch's threads.
#include "dppo/util/threads.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "dppo/algo/value_losses.h"
#include "dppo/config/config_file.h"
#include "dppo/runner/trainer.h"
#include "dppo/util/parallel.h"

namespace dppo {
namespace {

const int kCores = static_cast<int>(std::thread::hardware_concurrency());

// LOCAL_WORLD_SIZE for one scope, then back as it was
class LocalRanks {
 public:
  explicit LocalRanks(const char* value) {
    if (const char* old = std::getenv("LOCAL_WORLD_SIZE")) old_ = old;
    value ? setenv("LOCAL_WORLD_SIZE", value, 1) : unsetenv("LOCAL_WORLD_SIZE");
  }
  ~LocalRanks() {
    old_.empty() ? unsetenv("LOCAL_WORLD_SIZE") : setenv("LOCAL_WORLD_SIZE", old_.c_str(), 1);
  }

 private:
  std::string old_;
};

TEST(Threads, ZeroIsEveryCoreOrTheLocalRanksShare) {
  const LocalRanks alone(nullptr);
  EXPECT_EQ(resolve_threads(3), 3);
  EXPECT_EQ(resolve_threads(0), kCores);
  {
    const LocalRanks two("2");
    EXPECT_EQ(resolve_threads(0), std::max(1, kCores / 2));
    EXPECT_EQ(resolve_threads(5), 5);  // an explicit count is kept
  }
  const LocalRanks many("1000");
  EXPECT_EQ(resolve_threads(0), 1);  // never none
  const LocalRanks garbage("two");
  EXPECT_EQ(resolve_threads(0), kCores);
}

TEST(Threads, TrainingWithZeroTorchThreadsUsesEveryCore) {
  const LocalRanks alone(nullptr);
  const int before = torch::get_num_threads();
  torch::set_num_threads(1);  // what LibTorch chose by itself on a 2-vCPU machine
  TrainConfig config;
  apply_config_file(config, DPPO_SOURCE_DIR "/configs/pendulum_ppo.toml");
  config.env.num_envs = 16;
  config.runner.steps_per_env = 8;
  config.runner.iterations = 1;
  config.runner.torch_threads = 0;
  const auto dir = std::filesystem::temp_directory_path() / "dppo_threads_test";
  std::filesystem::remove_all(dir);
  TrainOptions options;
  options.run_dir = dir;
  options.print_progress = false;
  train(config, options);
  EXPECT_EQ(torch::get_num_threads(), kCores);
  torch::set_num_threads(before);
  std::filesystem::remove_all(dir);
}

// LibTorch's thread count for one scope
class TorchThreads {
 public:
  explicit TorchThreads(int threads) : before_(torch::get_num_threads()) {
    torch::set_num_threads(threads);
  }
  ~TorchThreads() { torch::set_num_threads(before_); }

 private:
  int before_;
};

// The system threads that ran f's chunks over [0, items), after checking that the chunks cover
// the range once.
std::set<std::thread::id> threads_that_ran(int64_t items, int64_t grain) {
  std::mutex mutex;
  std::set<std::thread::id> threads;
  std::vector<int> visits(items, 0);
  parallel_for(0, items, grain, [&](int64_t begin, int64_t end) {
    const std::lock_guard<std::mutex> lock(mutex);
    threads.insert(std::this_thread::get_id());
    for (int64_t i = begin; i < end; ++i) ++visits[i];
  });
  for (int64_t i = 0; i < items; ++i) EXPECT_EQ(visits[i], 1) << "item " << i;
  return threads;
}

// at::parallel_for compiled without OpenMP (as the rest of the project is) runs on one thread
TEST(Threads, RowKernelsRunOnEveryTorchThread) {
  const TorchThreads two(2);
  EXPECT_EQ(threads_that_ran(1000, 10).size(), 2u);
  EXPECT_EQ(threads_that_ran(15, 10).size(), 2u);  // two chunks of at least the grain
  EXPECT_EQ(threads_that_ran(10, 10).size(), 1u);  // one grain: not split
  const TorchThreads one(1);
  EXPECT_EQ(threads_that_ran(1000, 10).size(), 1u);
}

TEST(Threads, AnExceptionInAChunkReachesTheCaller) {
  const TorchThreads two(2);
  EXPECT_THROW(parallel_for(0, 100, 1,
                            [](int64_t begin, int64_t) {
                              if (begin > 0) throw std::runtime_error("chunk failed");
                            }),
               std::runtime_error);
}

// rows are independent, so the loss and its gradient do not depend on the thread count
TEST(Threads, TheEnergyDistanceIsTheSameOnOneOrTwoThreads) {
  torch::manual_seed(3);
  const auto pred = torch::randn({300, 50}), target = torch::randn({300, 40});
  const auto loss_and_grad = [&](int threads) {
    const TorchThreads scope(threads);
    const auto x = pred.clone().requires_grad_(true);
    const auto loss = energy_distance(x, target);
    loss.backward();
    return std::make_pair(loss.item<double>(), x.grad());
  };
  const auto [loss1, grad1] = loss_and_grad(1);
  const auto [loss2, grad2] = loss_and_grad(2);
  EXPECT_EQ(loss1, loss2);
  EXPECT_TRUE(torch::equal(grad1, grad2));
}

}  // namespace
}  // namespace dppo
