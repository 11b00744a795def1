// Thread counts of 0 ("every core") resolve to the cores, for the env pool and for LibTorch.
#include "dppo/util/threads.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cstdlib>
#include <filesystem>
#include <thread>

#include "dppo/config/config_file.h"
#include "dppo/runner/trainer.h"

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

}  // namespace
}  // namespace dppo
